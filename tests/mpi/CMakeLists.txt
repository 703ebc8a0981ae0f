# tests/mpi - `aerolin sweep` as an MPI job (cli/sweep_mpi.c, the aerolin-mpi helper): 1, 2 and 3
# ranks on this machine give the single-process output byte for byte; errors exit without a hang
# and are printed once. Registered only when aerolin-mpi is built (cli/CMakeLists.txt, AEROLIN_MPI)
# and mpirun is found: CI installs Open MPI (scripts/setup.sh), so there they run.
if(NOT TARGET aerolin-mpi)
  return()
endif()
find_program(AEROLIN_MPIRUN NAMES mpirun mpiexec DOC "the MPI launcher the MPI tests use")
find_package(Python3 COMPONENTS Interpreter)
if(NOT AEROLIN_MPIRUN OR NOT Python3_Interpreter_FOUND)
  return()
endif()
set(mpi_env "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/lsan.supp:print_suppressions=0")
if(AEROLIN_SANITIZE)
  # Under ASan, Open MPI leaves allocations of its dlopen'ed plugins (mca_*.so, unloaded at
  # MPI_Finalize, so LeakSanitizer cannot even name them) past MPI_Finalize: leak reports here
  # would be Open MPI's. ASan's access checks and UBSan stay on; the sweep's own allocations are
  # leak-checked by tests/sweep, and sweep_mpi.c frees each of its buffers on every path.
  set(mpi_env "LSAN_OPTIONS=detect_leaks=0")
endif()
foreach(t identical errors)
  add_test(NAME mpi_sweep_${t}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/mpi_test.py $<TARGET_FILE:aerolin>
                   ${AEROLIN_MPIRUN} ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work_${t} ${t})
  set_tests_properties(mpi_sweep_${t} PROPERTIES ENVIRONMENT "${mpi_env}" TIMEOUT 600 LABELS mpi)
endforeach()
