# tests/scale_front - the front end at any size: flat sums, let chains, nesting, constant budget.
if(NOT TARGET aerolin_gen)
  return()
endif()
add_executable(scale_front_test test_scale_front.c)
target_link_libraries(scale_front_test PRIVATE aerolin_gen)
add_test(NAME scale_front COMMAND scale_front_test)
# A hang guard, not a speed requirement: each case takes well under a second in a normal build, but
# the whole test takes about 140 s under ASan+UBSan (Debug) and twice that on a loaded machine.
set_tests_properties(scale_front PROPERTIES TIMEOUT 3000
  ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_SOURCE_DIR}/tests/frontend/lsan.supp:print_suppressions=0")
