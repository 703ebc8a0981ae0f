# tests/daveml: the DAVE-ML importer (generator/front/daveml*.c) and `aerolin verify` (cli/verify.c).
if(NOT TARGET aerolin_gen)
  return()
endif()

add_executable(daveml_test test_daveml.c)
target_link_libraries(daveml_test PRIVATE aerolin_cli)

# Translation: MathML forms, tables, bindings, check-case reading and the error messages; then
# `aerolin verify` on a file of ours whose check cases are wrong on purpose.
add_test(NAME daveml_translate COMMAND daveml_test --cases ${CMAKE_CURRENT_SOURCE_DIR}/cases)

# Check cases of our own (values worked by hand, see the file): table extrapolation per DAVE-ML
# extrapolate attribute, independentVarRef limits, a 2-D table's data order.
add_test(NAME daveml_verify_extrapolation
         COMMAND daveml_test --verify ${CMAKE_CURRENT_SOURCE_DIR}/cases/extrapolation.dml 5)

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
    nesc-f16/F16_prop.dml:9
    # no check cases: the files must still translate, generate and compile
    nesc-f16/F16_inertia.dml:0
    examples/twoD_table.dml:0
    examples/aero_cm.dml:0
    examples/simple_aero.dml:0
    examples/simplest_aero.dml:0)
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

# Ungridded tables are not supported: refused with the element and its line.
add_test(NAME daveml_refuse_twoD_ungridded
         COMMAND daveml_test --refuse ${daveml_data}/examples/twoD_ungridded.dml
                 "twoD_ungridded.dml:102: error: <ungriddedTableDef>: ungridded tables are not supported"
                 "twoD_ungridded.dml:163: error: <griddedTableRef gtID=\"CLBAlfaFlap_Table\"> refers to the ungriddedTableDef at line 102")
add_test(NAME daveml_refuse_threeD_ungridded
         COMMAND daveml_test --refuse ${daveml_data}/examples/threeD_ungridded.dml
                 "threeD_ungridded.dml:71: error: <ungriddedTableDef>: ungridded tables are not supported"
                 "threeD_ungridded.dml:136: error: <ungriddedTableRef>: ungridded tables are not supported")

# daveml_test runs `aerolin verify` as a library, not from the installed layout the command finds
# its templates in (cli/paths.c): point it at the source templates.
get_property(daveml_tests DIRECTORY PROPERTY TESTS)
set_tests_properties(${daveml_tests} PROPERTIES ENVIRONMENT "AEROLIN_TEMPLATES=${AEROLIN_TEMPLATE_DIR}")
