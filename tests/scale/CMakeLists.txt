# tests/scale - models as large as issue 8 asks: a 100 000-let chain and a 100 000-term sum generate correct, compilable C.
if(NOT TARGET aerolin OR NOT AEROLIN_HAVE_GENERATOR)
  return()
endif()
find_package(Python3 COMPONENTS Interpreter)
# clang compiles the 100 000-statement functions at -O0 in about a minute; gcc 12's -O0 register
# allocation grows faster than linearly with function size (over 17 CPU-minutes here), so gcc is the
# fallback only.
find_program(SCALE_CC NAMES clang gcc)
if(NOT Python3_Interpreter_FOUND OR NOT SCALE_CC)
  message(WARNING "aerolin: python3 or a C compiler not found, the scale tests are not registered")
  return()
endif()

set(scale_common -DPYTHON=${Python3_EXECUTABLE} -DSYNTH=${CMAKE_CURRENT_SOURCE_DIR}/synth.py
                 -DAEROLIN=$<TARGET_FILE:aerolin> -DCC=${SCALE_CC}
                 -DCHECK=${CMAKE_CURRENT_SOURCE_DIR}/test_scale.c
                 -DOUTDIR=${CMAKE_CURRENT_BINARY_DIR})
# Generation used to recurse once per let (DAG conversion, printing): exit 139 near 6 000.
add_test(NAME scale_chain_100k
         COMMAND ${CMAKE_COMMAND} ${scale_common} -DKIND=chain -DN=100000 -DNAME=chain
                 -DDEFS=-DSCALE_CHAIN -P ${CMAKE_CURRENT_SOURCE_DIR}/scale_run.cmake)
# GiNaC's parser used to read the sum as text nested once per term: exit 139 near 8 000.
add_test(NAME scale_flat_sum_100k
         COMMAND ${CMAKE_COMMAND} ${scale_common} -DKIND=sum -DN=100000 -DNAME=flatsum
                 -DDEFS=-DSCALE_SUM -P ${CMAKE_CURRENT_SOURCE_DIR}/scale_run.cmake)
# explain walks every definition's chain rule: about 90 s at 100 000 here, many times that under
# the sanitizers, so the sanitizer build checks the same path at 20 000 (far past the old crash).
if(AEROLIN_SANITIZE)
  set(explain_n 20000)
else()
  set(explain_n 100000)
endif()
add_test(NAME scale_explain_chain_100k
         COMMAND ${CMAKE_COMMAND} -DPYTHON=${Python3_EXECUTABLE}
                 -DSYNTH=${CMAKE_CURRENT_SOURCE_DIR}/synth.py -DN=${explain_n}
                 -DAEROLIN=$<TARGET_FILE:aerolin> -DOUTDIR=${CMAKE_CURRENT_BINARY_DIR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/explain_run.cmake)
# Hang guards only (generous: sanitizers, a loaded machine); nothing here measures speed.
set_tests_properties(scale_chain_100k scale_flat_sum_100k scale_explain_chain_100k
                     PROPERTIES TIMEOUT 3000 LABELS scale
                     ENVIRONMENT "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/lsan.supp:print_suppressions=0")
