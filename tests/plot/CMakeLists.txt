# tests/plot - `aerolin plot` and the --plot options of simulate, modes and sweep (cli/plot*.c):
#   plot_kinds     every picture of the fixtures to PNG and SVG, checked as images (Python's
#                  standard library: PNG chunks, CRCs, size, pixel data; SVG as XML) and the data
#                  of the gnuplot scripts against the sweep CSV's spec
#   plot_errors    bad input and failing or missing gnuplot: exit status, message, no file left
#   plot_commands  modes --plot and simulate --plot on the Navion (compiles the model)
#   plot_sweep     a real `aerolin sweep` of the Navion drawn, and sweep --plot
# The picture tests exit 77 (skipped) without gnuplot; plot_errors runs without it. gnuplot is a
# child process, not instrumented: the sanitizer build runs these tests too.
if(NOT TARGET aerolin)
  return()
endif()
find_package(Python3 COMPONENTS Interpreter)
if(NOT Python3_EXECUTABLE)
  message(STATUS "aerolin: no python3; the plot tests are not registered")
  return()
endif()
set(plot_env "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/lsan.supp:print_suppressions=0")
foreach(t kinds errors commands sweep)
  add_test(NAME plot_${t}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/plot_test.py $<TARGET_FILE:aerolin>
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work_${t} ${t})
  set_tests_properties(plot_${t} PROPERTIES ENVIRONMENT "${plot_env}" SKIP_RETURN_CODE 77 TIMEOUT 600)
endforeach()
