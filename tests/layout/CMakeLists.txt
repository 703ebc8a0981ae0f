# tests/layout - the architecture as a test: no source file over 1000 lines or function over 150,
# no include cycle, no call cycle between files, and each stage uses only the stages before it.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(check ${CMAKE_CURRENT_SOURCE_DIR}/check_layout.py)
add_test(NAME layout_sizes COMMAND Python3::Interpreter ${check} sizes ${PROJECT_SOURCE_DIR})
add_test(NAME layout_includes COMMAND Python3::Interpreter ${check} includes ${PROJECT_SOURCE_DIR})
# The call graph comes from the object files: what each one defines and what it takes from others.
set(objects $<TARGET_OBJECTS:aerolin_rt>)
if(TARGET aerolin_gen)
  list(APPEND objects $<TARGET_OBJECTS:aerolin_gen> $<TARGET_OBJECTS:aerolin_cli>
                      $<TARGET_OBJECTS:aerolin>)
endif()
add_test(NAME layout_calls COMMAND Python3::Interpreter ${check} calls ${PROJECT_SOURCE_DIR} "${objects}"
         COMMAND_EXPAND_LISTS)
add_test(NAME layout_docs COMMAND Python3::Interpreter ${check} docs ${PROJECT_SOURCE_DIR})
