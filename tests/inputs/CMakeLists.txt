# tests/inputs: input files that are devices, directories, FIFOs, too large, with a byte-order mark,
# XML entities or a 10 MB name (generator/front/readfile.c, lexer.c, daveml.c, base/diag.c).
if(NOT TARGET aerolin)
  return()
endif()
find_package(Python3 COMPONENTS Interpreter)
if(NOT Python3_Interpreter_FOUND)
  message(STATUS "aerolin: python3 not found; the inputs tests are not registered")
  return()
endif()
set(inputs_flags "")
if(AEROLIN_SANITIZE)
  set(inputs_flags --sanitized)
endif()
foreach(t dev_zero directory fifo too_large bom entities long_name)
  add_test(NAME inputs_${t}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/inputs_test.py
                   $<TARGET_FILE:aerolin> ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR} ${t}
                   ${inputs_flags})
  # Generous: only a regression (a FIFO waited on, /dev/zero read) comes near it.
  # Messages are compared exactly: LSan must not append its summary of used suppressions.
  set_tests_properties(inputs_${t} PROPERTIES TIMEOUT 600 ENVIRONMENT
                       "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/lsan.supp:print_suppressions=0")
endforeach()
