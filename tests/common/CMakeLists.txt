# tests/common - helpers shared by the published-data tests (tests/navion, tests/b747, tests/modes), built once as aerolin_testkit.
# Areas link it by name; CMake resolves target names when it generates, so the order in which the
# top-level build adds tests/*/ (alphabetical: b747 comes before common) does not matter. Do not
# guard its use with if(TARGET aerolin_testkit), which would depend on that order.
add_library(aerolin_testkit STATIC refcheck.c)
# Only the descriptor ABI header (templates/aerolin_model.h) is needed, not the runtime.
target_include_directories(aerolin_testkit PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/templates)
target_link_libraries(aerolin_testkit PUBLIC m)
