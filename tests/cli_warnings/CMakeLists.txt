# tests/cli_warnings - the warnings (non-equilibrium point, unused parameter, carried point), the modes header's labels, explain's wording and the text noise floor (issue 9).
if(NOT TARGET aerolin)
  return()
endif()
find_package(Python3 COMPONENTS Interpreter)
if(NOT Python3_Interpreter_FOUND)
  message(STATUS "aerolin: python3 not found; the cli_warnings tests are not registered")
  return()
endif()
foreach(t not_equilibrium unused_parameter carried_point explain modes_header noise_floor)
  add_test(NAME cli_warnings_${t}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli_warnings_test.py
                   $<TARGET_FILE:aerolin> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR} ${t})
  set_tests_properties(cli_warnings_${t} PROPERTIES TIMEOUT 900)
endforeach()
