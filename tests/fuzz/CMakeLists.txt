# tests/fuzz: libFuzzer harnesses (model front end, DAVE-ML importer, CSV reader) and their regression replay.
# Every build: fuzz_replay_TARGET, the harness with replay_main.c, runs each file of regressions/TARGET
# (CTest fuzz_regress_TARGET), so every input that ever crashed stays fixed, under gcc and the sanitizers.
# With -DAEROLIN_FUZZ=ON (clang): fuzz_TARGET, the libFuzzer binaries that scripts/run-fuzz.sh runs.
if(NOT TARGET aerolin_gen)
  return()
endif()

set(fuzz_targets model daveml csv)
set(fuzz_env "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/lsan.supp:print_suppressions=0")

if(AEROLIN_FUZZ)
  # Coverage feedback from the code under test; the harnesses themselves get it from -fsanitize=fuzzer.
  target_compile_options(aerolin_gen PRIVATE ${AEROLIN_FUZZ_COMPILE_FLAGS})
  add_custom_target(fuzz)
endif()

foreach(t ${fuzz_targets})
  add_executable(fuzz_replay_${t} fuzz_${t}.c fuzz_common.c replay_main.c)
  target_link_libraries(fuzz_replay_${t} PRIVATE aerolin_gen)
  if(AEROLIN_FUZZ)
    # aerolin_gen's coverage hooks need the sanitizer runtime's stubs, not libFuzzer.
    target_link_options(fuzz_replay_${t} PRIVATE -fsanitize=fuzzer-no-link)
    add_executable(fuzz_${t} fuzz_${t}.c fuzz_common.c)
    target_compile_options(fuzz_${t} PRIVATE ${AEROLIN_FUZZ_LINK_FLAGS})
    target_link_options(fuzz_${t} PRIVATE ${AEROLIN_FUZZ_LINK_FLAGS})
    target_link_libraries(fuzz_${t} PRIVATE aerolin_gen)
    add_dependencies(fuzz fuzz_${t})
  endif()
  add_test(NAME fuzz_regress_${t}
           COMMAND fuzz_replay_${t} ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${t})
  set_tests_properties(fuzz_regress_${t} PROPERTIES ENVIRONMENT "${fuzz_env}" TIMEOUT 600)
endforeach()
# The replay itself must fail when it has nothing to replay (a mistyped directory would otherwise pass).
add_test(NAME fuzz_replay_refuses_missing COMMAND fuzz_replay_csv ${CMAKE_CURRENT_SOURCE_DIR}/regressions/none)
set_tests_properties(fuzz_replay_refuses_missing PROPERTIES WILL_FAIL TRUE)
