# tests/cache - the compiled-model cache of the CLI (cli/cache.c): hits, keys, --no-cache, corrupt,
# refused and symlinked entries, LRU eviction, concurrent runs. Each test has its own cache dir.

# Every test of the tree (not only these) runs with a compiled-model cache inside the build tree,
# never the user's ~/.cache: ctest includes this file before running any test, and what it sets
# is the environment of every test (a test's own ENVIRONMENT property still wins).
set(aerolin_test_env ${PROJECT_BINARY_DIR}/aerolin_test_env.cmake)
file(WRITE ${aerolin_test_env}
     "# written by tests/cache/CMakeLists.txt: the tests' compiled-model cache, never ~/.cache\n"
     "set(ENV{AEROLIN_CACHE_DIR} \"${PROJECT_BINARY_DIR}/test-model-cache\")\n")
set_property(DIRECTORY ${PROJECT_SOURCE_DIR} APPEND PROPERTY TEST_INCLUDE_FILES ${aerolin_test_env})

if(NOT TARGET aerolin)
  return()
endif()
find_package(Python3 COMPONENTS Interpreter)
if(NOT Python3_FOUND)
  message(STATUS "aerolin: python3 not found; the cache tests are not registered")
  return()
endif()
set(cache_tests hit location key_model key_compiler no_cache corrupt refused_dir refused_entry symlink
    eviction concurrent test_env)
foreach(t ${cache_tests})
  add_test(NAME cache_${t}
           COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/cache_test.py
                   $<TARGET_FILE:aerolin> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/${t} ${t})
  set_tests_properties(cache_${t} PROPERTIES
    ENVIRONMENT "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/lsan.supp:print_suppressions=0;AEROLIN_TEST_CACHE_DIR=${PROJECT_BINARY_DIR}/test-model-cache")
endforeach()
