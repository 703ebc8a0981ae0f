# tests/frontend: the generator's front end (generator/front/*.c, base/diag.c).
if(NOT TARGET aerolin_gen)
  return()
endif()

add_executable(frontend_test test_frontend.c)
target_link_libraries(frontend_test PRIVATE aerolin_gen)

# Run from this directory so that file names in the messages are the relative,
# stable ones the .expected files spell out. The suppressions cover GiNaC/CLN's
# own leaks (a CLN buffer, objects lost when GiNaC throws) in sanitizer builds.
set(frontend_env "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0")

add_test(NAME frontend_good COMMAND frontend_test WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(frontend_good PROPERTIES ENVIRONMENT "${frontend_env}")

# One test per bad model: bad/NAME.aero must give exactly the lines of bad/NAME.expected.
file(GLOB frontend_bad RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/bad/*.aero)
foreach(model ${frontend_bad})
  get_filename_component(name ${model} NAME_WE)
  add_test(NAME frontend_bad_${name} COMMAND frontend_test --bad ${model}
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(frontend_bad_${name} PROPERTIES ENVIRONMENT "${frontend_env}")
endforeach()
