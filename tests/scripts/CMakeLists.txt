# tests/scripts - scripts/setup.sh's progress lines, log and failure report (scripts_test.py).
find_package(Python3 COMPONENTS Interpreter)
if(NOT Python3_Interpreter_FOUND)
  message(STATUS "aerolin: python3 not found; the scripts tests are not registered")
  return()
endif()
add_test(NAME scripts_setup_failure
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/scripts_test.py
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work)
set_tests_properties(scripts_setup_failure PROPERTIES TIMEOUT 600)
