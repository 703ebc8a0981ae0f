# tests/tables: gridded tables in the model language, from the parser through the generated C.
if(NOT TARGET aerolin_gen)
  return()
endif()

# Lookups in generated C (compiled with the project's C compiler, warnings as errors, loaded
# with dlopen): 1-D to 5-D, clamp and linear extrapolation, cubic, derivatives, CSV, DAVE-ML.
add_executable(tables_test test_tables.c)
target_include_directories(tables_test PRIVATE ${AEROLIN_TEMPLATE_DIR})
target_compile_definitions(tables_test PRIVATE TABLES_CC="${CMAKE_C_COMPILER}"
                                               AEROLIN_TEMPLATE_DIR="${AEROLIN_TEMPLATE_DIR}")
target_link_libraries(tables_test PRIVATE aerolin_cli)
set(tables_env "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/lsan.supp:print_suppressions=0")
add_test(NAME tables_generated COMMAND tables_test WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(tables_generated PROPERTIES ENVIRONMENT "${tables_env}")

# One test per bad model: bad/NAME.aero must give exactly the lines of bad/NAME.expected.
file(GLOB tables_bad RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/bad/*.aero)
foreach(model ${tables_bad})
  get_filename_component(name ${model} NAME_WE)
  add_test(NAME tables_bad_${name} COMMAND tables_test --bad ${model}
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(tables_bad_${name} PROPERTIES ENVIRONMENT "${tables_env}")
endforeach()

# A small aircraft with tabulated aerodynamics: its build-time derivative check must pass (the
# test tables_plane_check). The CSV it reads regenerates it too (the generator's depfile lists it).
aerolin_add_model(tables_plane MODEL tables_plane.aero)

# The check's breakpoint warning, on that model with a point moved onto breakpoints.
add_executable(tables_check_test test_tables_check.c)
target_link_libraries(tables_check_test PRIVATE tables_plane_model aerolin_rt)
add_test(NAME tables_check_warning COMMAND tables_check_test)
