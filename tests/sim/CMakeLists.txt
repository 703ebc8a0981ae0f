# tests/sim - the nonlinear simulation (runtime/src/sim*.c, signal*.c) and `aerolin simulate`.
#   sim_unit    hand models (the generator builds them): a closed-form step response through an
#               implicit der(), a stiff 1 ms lag (step count), a right-hand side leaving its domain,
#               limits, every signal kind, bad specs
#   sim_navion  the Navion trimmed level: small and large elevator doublets, nonlinear vs linear
set(sim_test_includes ${PROJECT_SOURCE_DIR}/tests/runtime)

if(TARGET aerolin)
  aerolin_add_model(sim_oscillator MODEL oscillator.aero)
  aerolin_add_model(sim_lag MODEL lag.aero)
  aerolin_add_model(sim_domain MODEL domain.aero)
  add_executable(sim_unit test_sim.c)
  target_include_directories(sim_unit PRIVATE ${sim_test_includes})
  target_link_libraries(sim_unit PRIVATE sim_oscillator_model sim_lag_model sim_domain_model aerolin_rt m)
  add_test(NAME sim_unit COMMAND sim_unit WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endif()

if(TARGET navion_model)
  add_executable(sim_navion test_sim_navion.c)
  target_include_directories(sim_navion PRIVATE ${sim_test_includes})
  target_link_libraries(sim_navion PRIVATE navion_model aerolin_rt m)
  add_test(NAME sim_navion COMMAND sim_navion)
endif()

# `aerolin simulate` end to end (simulate_test.py); scipy: Debian's python3 with numpy and scipy
# (the python3 first on PATH may lack them), octave: octave-cli reading the .mat and .m; both
# skipped (77) without their client.
if(TARGET aerolin)
  find_package(Python3 COMPONENTS Interpreter)
  set(AEROLIN_SIM_CLIENT_PYTHON ${AEROLIN_CLIENT_PYTHON}) # the root CMakeLists.txt's Debian python3
  set(sim_env "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/lsan.supp:print_suppressions=0")
  foreach(t bad domain table_domain navion scipy octave)
    if(t STREQUAL "scipy")
      set(py ${AEROLIN_SIM_CLIENT_PYTHON})
    else()
      set(py ${Python3_EXECUTABLE})
    endif()
    if(NOT py)
      continue()
    endif()
    add_test(NAME sim_cli_${t}
             COMMAND ${py} ${CMAKE_CURRENT_SOURCE_DIR}/simulate_test.py $<TARGET_FILE:aerolin>
                     ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work_${t} ${t})
    set_tests_properties(sim_cli_${t} PROPERTIES ENVIRONMENT "${sim_env}" SKIP_RETURN_CODE 77 TIMEOUT 600)
  endforeach()
endif()
