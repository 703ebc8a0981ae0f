# tests/runtime: the runtime library against a hand-written toy model (and its deliberately wrong twin).
add_library(runtime_toy_model STATIC toy_model.c)
target_include_directories(runtime_toy_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${AEROLIN_TEMPLATE_DIR})
target_link_libraries(runtime_toy_model PUBLIC m)
set_target_properties(runtime_toy_model PROPERTIES C_STANDARD 99)

foreach(t names linearize numjac check json alloc number)
  add_executable(runtime_test_${t} test_${t}.c)
  target_link_libraries(runtime_test_${t} PRIVATE aerolin_rt runtime_toy_model)
  add_test(NAME runtime_${t} COMMAND runtime_test_${t})
endforeach()
# Every malloc/calloc/realloc the runtime's objects make goes through the test's counters.
target_link_options(runtime_test_alloc PRIVATE -Wl,--wrap=malloc,--wrap=calloc,--wrap=realloc)

# The per-model check program, as a generated model's build would make it.
add_executable(runtime_toy_check toy_check_main.c)
target_link_libraries(runtime_toy_check PRIVATE aerolin_rt runtime_toy_model)
add_test(NAME runtime_toy_check COMMAND runtime_toy_check --samples 5)

add_executable(runtime_toy_wrong_check toy_check_main.c)
target_compile_definitions(runtime_toy_wrong_check PRIVATE TOY_CHECK_MODEL=toy_model_wrong)
target_link_libraries(runtime_toy_wrong_check PRIVATE aerolin_rt runtime_toy_model)
# exits 1 ...
add_test(NAME runtime_toy_wrong_check_fails COMMAND runtime_toy_wrong_check --samples 5)
set_tests_properties(runtime_toy_wrong_check_fails PROPERTIES WILL_FAIL TRUE)
# ... and names the wrong entry as the worst one, marked FAIL
add_test(NAME runtime_toy_wrong_check_names_entry COMMAND runtime_toy_wrong_check --samples 5)
set_tests_properties(runtime_toy_wrong_check_names_entry PROPERTIES
  PASS_REGULAR_EXPRESSION "worst entries[^\n]*\n[^\n]*\n  fx\\[q\\]\\[w\\] \\(M_w\\) [^\n]*FAIL")

# The Jacobian patterns of two generated models (navion: implicit, f16: explicit), through the
# runtime: what jac writes, the explicit fast path against the general one, bad patterns.
add_executable(runtime_test_pattern test_pattern.c)
target_link_libraries(runtime_test_pattern PRIVATE aerolin_rt navion_model f16_model)
add_test(NAME runtime_pattern COMMAND runtime_test_pattern)
