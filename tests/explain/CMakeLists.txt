# tests/explain - the derivation report (generator/explain/): textbook derivations, Navion, determinism (also of the F-16 through the command).
if(NOT TARGET aerolin_gen)
  return()
endif()

add_executable(explain_test test_explain.c)
target_link_libraries(explain_test PRIVATE aerolin_gen m)
# The Navion checks compare with the generated code, an independent path (diff -> CSE -> C).
if(TARGET navion_model)
  target_link_libraries(explain_test PRIVATE navion_model)
  target_compile_definitions(explain_test PRIVATE EXPLAIN_HAVE_NAVION_MODEL)
endif()
if(TARGET b747_fc2_model)
  target_link_libraries(explain_test PRIVATE b747_fc2_model)
  target_compile_definitions(explain_test PRIVATE EXPLAIN_HAVE_B747_MODEL)
endif()

# GiNaC/CLN leak the half-built object when an evaluation throws (the 1/0 of the singular point).
set(explain_env "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0")

# Relative model paths, so the reports name the files as a user in the source tree would.
add_test(NAME explain_derivations
         COMMAND explain_test tests/explain/textbook.aero models/navion.aero models/b747_fc2.aero
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})

# Table lookups print by the table's name (the tables test model, reused by path).
add_test(NAME explain_tables COMMAND explain_test --tables tests/tables/tables_plane.aero
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})

# The same report from separate processes, one of which loaded another model first (other GiNaC
# serial numbers, so another internal term order), must be byte-identical.
set(explain_warmup_navion tests/explain/textbook.aero)
set(explain_warmup_textbook models/navion.aero)
foreach(model models/navion.aero tests/explain/textbook.aero)
  get_filename_component(name ${model} NAME_WE)
  foreach(format text md)
    add_test(NAME explain_deterministic_${name}_${format}
             COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:explain_test> -DMODEL=${model}
                     -DFORMAT=${format} -DWARMUP=${explain_warmup_${name}}
                     -DOUTDIR=${CMAKE_CURRENT_BINARY_DIR}
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/deterministic.cmake
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  endforeach()
endforeach()

# The F-16 (floats everywhere, table lookups, nested if()s) through the command, eight processes
# per format: before its numbers were exact (gx_exact), two or three different reports came out
# of six runs, the float sums rounded in GiNaC's run-dependent term order.
# The sanitizer build (AEROLIN_SANITIZE) runs it three times: a run there takes eight times as long.
set(explain_cli_runs 8)
if(AEROLIN_SANITIZE)
  set(explain_cli_runs 3)
endif()
if(TARGET aerolin)
  foreach(format text markdown)
    add_test(NAME explain_deterministic_f16_cli_${format}
             COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:aerolin> -DMODEL=models/f16.aero
                     -DFORMAT=${format} -DRUNS=${explain_cli_runs} -DOUTDIR=${CMAKE_CURRENT_BINARY_DIR}
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/deterministic_cli.cmake
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  endforeach()
endif()

get_property(explain_tests DIRECTORY PROPERTY TESTS)
set_tests_properties(${explain_tests} PROPERTIES ENVIRONMENT "${explain_env}")
