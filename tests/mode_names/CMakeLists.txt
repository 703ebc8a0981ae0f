# tests/mode_names - mode names that do not depend on the axes: every bundled model at every trim, body vs stability axes, and the classical five where published.
#   mode_names_rules           the generated Navion and 747 over their speed range: the names stay
#                              when the classifier is not told the angle to stability axes or
#                              the reference lengths (the rules' own tolerance)
#   mode_names_{navion,b747,f16}  `aerolin modes --axes body|stability` at the named trims and
#                              level trims over a range of V: the same names for the full system
#                              and both subsystems; the classical five with the published values
# All run under the sanitizer build too (the program and the library are instrumented alike).
if(TARGET navion_model AND TARGET b747_fc2_model)
  add_executable(mode_names_rules test_mode_names_rules.c)
  target_include_directories(mode_names_rules PRIVATE ${PROJECT_SOURCE_DIR}/tests/runtime)
  target_link_libraries(mode_names_rules PRIVATE navion_model b747_fc2_model aerolin_rt m)
  add_test(NAME mode_names_rules COMMAND mode_names_rules)
endif()

find_package(Python3 COMPONENTS Interpreter)
if(TARGET aerolin AND Python3_Interpreter_FOUND)
  foreach(case navion b747 f16)
    add_test(NAME mode_names_${case}
             COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/mode_names_test.py
                     $<TARGET_FILE:aerolin> ${PROJECT_SOURCE_DIR} ${case})
    # A hang guard only: the F-16 is compiled once (3 300 lines of C), slow under the sanitizers.
    set_tests_properties(mode_names_${case} PROPERTIES TIMEOUT 1800)
  endforeach()
endif()
