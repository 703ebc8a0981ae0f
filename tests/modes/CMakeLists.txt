# tests/modes - modal analysis, mode naming, axes and named derivatives (runtime/src: modes, axes).
add_executable(modes_unit test_modes_unit.c)
target_link_libraries(modes_unit PRIVATE aerolin_rt aerolin_testkit m)
# The TSV paths let the test check the published numbers it carries against the tree's copies.
add_test(NAME modes_unit
         COMMAND modes_unit ${PROJECT_SOURCE_DIR}/tests/data/cr96008_navion.tsv
                 ${PROJECT_SOURCE_DIR}/tests/data/cr2144_b747_fc2_power_approach.tsv
                 --json ${CMAKE_CURRENT_BINARY_DIR}/navion_modes.json)

find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME modes_json
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_modes_json.py
                   ${CMAKE_CURRENT_BINARY_DIR}/navion_modes.json)
  set_tests_properties(modes_json PROPERTIES DEPENDS modes_unit)
endif()

# The generated Navion (target made by aerolin_add_model in the top-level CMakeLists.txt).
if(TARGET navion_model)
  add_executable(modes_navion test_modes_navion.c)
  target_link_libraries(modes_navion PRIVATE navion_model aerolin_rt aerolin_testkit m)
  add_test(NAME modes_navion
           COMMAND modes_navion ${PROJECT_SOURCE_DIR}/tests/data/cr96008_navion.tsv)
endif()
