# tests/trim - the trim solver on hand-written models and (trim_navion) on the generated Navion.
set(TRIM_TEST_SOURCES test_trim.c navion_replica.c longitudinal.c scale_trap.c)

add_executable(trim_hand ${TRIM_TEST_SOURCES})
target_include_directories(trim_hand PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(trim_hand PRIVATE aerolin_rt m)
add_test(NAME trim_hand COMMAND trim_hand)

if(TARGET navion_model)
  add_executable(trim_navion ${TRIM_TEST_SOURCES})
  target_compile_definitions(trim_navion PRIVATE TRIM_WITH_GENERATED)
  target_include_directories(trim_navion PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(trim_navion PRIVATE navion_model aerolin_rt m)
  add_test(NAME trim_navion COMMAND trim_navion)
endif()
