# bench - aerolin_bench: generated f / jac / eval of the Navion against central differences (see README.md).
# gen_scale.py (how generation time grows with the model) is run by hand, not built or run by ctest: see README.md.
add_executable(aerolin_bench bench.c)
# The Navion with NAME_eval (gen --eval; the bundled navion_model has none). Without a generator
# only the committed generated/navion.c exists, and the bench skips eval.
if(AEROLIN_HAVE_GENERATOR)
  aerolin_add_model(navion_eval MODEL ../models/navion.aero GEN_ARGS --eval NO_BUILD_CHECK)
  target_link_libraries(aerolin_bench PRIVATE navion_eval_model m)
else()
  target_link_libraries(aerolin_bench PRIVATE navion_model m)
endif()
target_compile_options(aerolin_bench PRIVATE -O2)
# The figures are only meaningful with an optimised navion_model: it takes the build type's flags.
if(NOT CMAKE_BUILD_TYPE MATCHES "^(RelWithDebInfo|Release)$")
  message(STATUS "aerolin_bench: build type '${CMAKE_BUILD_TYPE}' - navion_model is not optimised; "
                 "use RelWithDebInfo (-O2, the default) for figures")
endif()

# aerolin_sim_bench: what the nonlinear simulation (CVODE) costs per simulated second, Navion and
# F-16 (run by hand; the figures are in docs/simulate.md).
add_executable(aerolin_sim_bench sim_bench.c)
target_link_libraries(aerolin_sim_bench PRIVATE navion_model f16_model aerolin_rt m)
target_compile_options(aerolin_sim_bench PRIVATE -O2)

# aerolin_sweep_bench: what one envelope-sweep point costs (trim, linearisation, derivatives,
# modes), cold and warm, against one LAPACKE_dgeev of the same A, and points/s at 1 and 2
# threads (run by hand; the figures are in README.md, "Sweeps").
add_executable(aerolin_sweep_bench sweep_bench.c)
target_link_libraries(aerolin_sweep_bench PRIVATE navion_model f16_model aerolin_rt m)
if(TARGET PkgConfig::LAPACKE) # the reference dgeev is called directly
  target_link_libraries(aerolin_sweep_bench PRIVATE PkgConfig::LAPACKE PkgConfig::OPENBLAS)
endif()
target_compile_options(aerolin_sweep_bench PRIVATE -O2)
if(NOT TARGET OpenMP::OpenMP_C)
  find_package(OpenMP COMPONENTS C)
endif()
if(TARGET OpenMP::OpenMP_C)
  target_link_libraries(aerolin_sweep_bench PRIVATE OpenMP::OpenMP_C)
endif()
