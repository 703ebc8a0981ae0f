# tests/daveml: the DAVE-ML importer (generator/daveml.c) and `aerolin verify` (generator/verify.c).
if(NOT TARGET aerolin_gen)
  return()
endif()

add_executable(daveml_test test_daveml.c)
target_link_libraries(daveml_test PRIVATE aerolin_gen ${CMAKE_DL_LIBS})

# Translation: MathML forms, tables, bindings, check-case reading and the error messages; then
# `aerolin verify` on a file of ours whose check cases are wrong on purpose.
add_test(NAME daveml_translate COMMAND daveml_test --cases ${CMAKE_CURRENT_SOURCE_DIR}/cases)

# Every check case (staticShot) of the bundled DAVE-ML files through the generated C. The counts
# are the numbers of staticShot elements in each file.
set(daveml_data ${PROJECT_SOURCE_DIR}/tests/data/daveml)
set(daveml_verify
    examples/trig_functions.dml:3
    examples/unary_and_binary_minus.dml:4
    examples/limited_variableDef.dml:5
    examples/switch_logic.dml:14
    examples/alpha_beta_to_alphaT_phi.dml:17
    examples/comparison_functions.dml:5
    examples/ceil_floor_min_max.dml:1
    examples/tables.dml:6
    examples/fiveD_table.dml:9
    examples/atmos_76.dml:42
    nesc-f16/F16_aero.dml:16
    nesc-f16/F16_prop.dml:9)
foreach(entry ${daveml_verify})
  string(REPLACE ":" ";" parts ${entry})
  list(GET parts 0 file)
  list(GET parts 1 shots)
  get_filename_component(name ${file} NAME_WE)
  add_test(NAME daveml_verify_${name} COMMAND daveml_test --verify ${daveml_data}/${file} ${shots})
endforeach()

# basic_functions.dml expects <quotient/> to be plain division (6 quotient 5 = 1.2); MathML 2 defines
# it as the integer part of the quotient (1), which is what aerolin computes. Only that value of that
# shot may fail.
add_test(NAME daveml_verify_basic_functions
         COMMAND daveml_test --verify ${daveml_data}/examples/basic_functions.dml 2 1
                 "FAIL 3 greater than zero"
                 "worst output quotient: |error| 0.2, tol 1e-08 (1 of 11 values outside tolerance)")
