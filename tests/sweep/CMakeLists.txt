# tests/sweep - envelope sweeps: the runtime API in C (lines, no allocation per point, failed rows,
# continuation, determinism over threads and line splits, records, errors, trim items) and the
# `aerolin sweep` command end to end (sweep_test.py). Both run in the sanitizer build too.
add_executable(sweep_test_api test_sweep_api.c)
target_include_directories(sweep_test_api PRIVATE ${PROJECT_SOURCE_DIR}/tests/runtime)
target_link_libraries(sweep_test_api PRIVATE aerolin_rt navion_model m)
# Every malloc/calloc/realloc of the runtime's objects goes through the test's counters.
target_link_options(sweep_test_api PRIVATE -Wl,--wrap=malloc,--wrap=calloc,--wrap=realloc)
add_test(NAME sweep_api COMMAND sweep_test_api)
set_tests_properties(sweep_api PROPERTIES TIMEOUT 600)

if(NOT TARGET aerolin)
  return()
endif()
find_package(Python3 COMPONENTS Interpreter)
if(NOT Python3_Interpreter_FOUND)
  message(STATUS "aerolin: python3 not found; the sweep command tests are not registered")
  return()
endif()
foreach(t determinism continuation failures independent grid_errors points progress json
          octave atomic plot)
  add_test(NAME sweep_cli_${t}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/sweep_test.py
                   $<TARGET_FILE:aerolin> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work_${t} ${t})
  set_tests_properties(sweep_cli_${t} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 1500)
endforeach()
