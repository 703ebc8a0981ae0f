# tests/lowering/CMakeLists.txt - lowering's order and the DAG's rewrites for cheaper Jacobians, in process.
if(NOT AEROLIN_HAVE_GENERATOR)
  message(STATUS "aerolin: no generator (GiNaC/nettle missing), lowering tests skipped")
  return()
endif()

add_executable(lowering_unit test_lowering.c)
target_link_libraries(lowering_unit PRIVATE aerolin_gen)
add_test(NAME lowering_unit COMMAND lowering_unit)
# Under AEROLIN_SANITIZE, GiNaC/CLN's own allocations at exit are not leaks of ours.
set_tests_properties(lowering_unit PROPERTIES ENVIRONMENT
  "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/lsan.supp:print_suppressions=0")
