# tests/navion - the generated Navion model against NASA CR-96008's published dimensional derivatives.
add_executable(navion_published test_navion_published.c)
target_link_libraries(navion_published PRIVATE navion_model aerolin_testkit m)
# The argument lets the test check the values it carries against the tree's copy of the report data.
add_test(NAME navion_published
         COMMAND navion_published ${PROJECT_SOURCE_DIR}/tests/data/cr96008_navion.tsv)
