# tests/b747 - the generated Boeing 747 (CR-2144 FC2) model against the report's published body-axis dimensional derivatives and modes.
# The model target exists once the top-level CMakeLists.txt has aerolin_add_model(b747_fc2 MODEL models/b747_fc2.aero).
if(TARGET b747_fc2_model)
  add_executable(b747_published test_b747_published.c)
  target_link_libraries(b747_published PRIVATE b747_fc2_model aerolin_testkit m)
  # The argument lets the test check the values it carries against the tree's copy of the report data.
  add_test(NAME b747_published
           COMMAND b747_published ${PROJECT_SOURCE_DIR}/tests/data/cr2144_b747_fc2_power_approach.tsv)

  # The five modes of the full A against CR-2144 Tables IX-5/IX-9, as is and with the printed M_u.
  add_executable(b747_modes test_b747_modes.c)
  target_link_libraries(b747_modes PRIVATE b747_fc2_model aerolin_rt aerolin_testkit m)
  add_test(NAME b747_modes
           COMMAND b747_modes ${PROJECT_SOURCE_DIR}/tests/data/cr2144_b747_fc2_power_approach.tsv)
endif()
