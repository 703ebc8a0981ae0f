# tests/readme - every command of README.md's sh blocks, in order, in a fresh clone (readme_test.py).
find_package(Python3 COMPONENTS Interpreter)
if(NOT Python3_Interpreter_FOUND)
  message(STATUS "aerolin: python3 not found; the readme tests are not registered")
  return()
endif()
add_test(NAME readme_extract COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/readme_test.py --self-test)
# The clone builds aerolin from scratch with scripts/run-main.sh (a plain build, as a newcomer's), so
# it is not registered in the sanitizer build: it would test the same plain build again, minutes
# longer, and its commands run the clone's binaries, not the sanitized ones. Nor without the
# generator: the README's commands need it.
if(NOT AEROLIN_SANITIZE AND TARGET aerolin)
  add_test(NAME readme_commands
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/readme_test.py
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work)
  # The hang guard covers a full build of the clone on two busy cores.
  set_tests_properties(readme_commands PROPERTIES LABELS readme TIMEOUT 5400 RUN_SERIAL TRUE)
endif()
