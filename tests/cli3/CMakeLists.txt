# tests/cli3 - end to end: aerolin trim, modes, linearize --trim/--axes and explain on the bundled Navion.
if(NOT TARGET aerolin)
  return()
endif()
find_package(Python3 COMPONENTS Interpreter)
if(NOT Python3_Interpreter_FOUND)
  message(STATUS "aerolin: python3 not found; the cli3 tests are not registered")
  return()
endif()
foreach(t trim_level trim_b747 trim_turn_pullup trim_general modes axes linearize_json failures help explain
          trim_problem trim_breakpoint trim_domain trim_failed_analysis numbers)
  add_test(NAME cli3_${t}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli3_test.py
                   $<TARGET_FILE:aerolin> ${PROJECT_SOURCE_DIR} ${t})
  set_tests_properties(cli3_${t} PROPERTIES TIMEOUT 1500)
endforeach()
