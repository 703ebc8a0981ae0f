# AerolinModel.cmake - aerolin_add_model(): generate C from a model, compile it, check its derivatives.
#
#   aerolin_add_model(<name> MODEL <file.aero> [DATA <files>...] [GEN_ARGS ...] [CHECK_ARGS ...]
#                     [NO_BUILD_CHECK])
#
# Creates
#   <name>_model        static library with the generated C (include dir has <name>.h)
#   <name>_check        program comparing symbolic and numeric Jacobians at every operating point
#                       and at random points around them; it runs as part of the build (the build
#                       fails on a mismatch) unless NO_BUILD_CHECK, and is also a CTest test.
# The generator runs with DEPENDS on the generator target, the model, every template and the DATA
# files the model reads (CSV tables, DAVE-ML files), so a change to any of them regenerates. Without GiNaC (no generator target) the committed copy in
# generated/<name>.c is compiled instead.

set(AEROLIN_CMAKE_DIR ${CMAKE_CURRENT_LIST_DIR})
file(GLOB AEROLIN_TEMPLATES CONFIGURE_DEPENDS ${AEROLIN_TEMPLATE_DIR}/*)

function(aerolin_add_model name)
  cmake_parse_arguments(AM "NO_BUILD_CHECK" "MODEL;OUTPUT_DIR" "DATA;GEN_ARGS;CHECK_ARGS" ${ARGN})
  if(NOT AM_MODEL)
    message(FATAL_ERROR "aerolin_add_model(${name}): MODEL is required")
  endif()
  get_filename_component(model_abs ${AM_MODEL} ABSOLUTE BASE_DIR ${PROJECT_SOURCE_DIR})
  # The model is named relative to the source tree so the banner has no absolute path.
  file(RELATIVE_PATH model_rel ${PROJECT_SOURCE_DIR} ${model_abs})
  set(data_abs "")
  foreach(f ${AM_DATA})
    get_filename_component(f_abs ${f} ABSOLUTE BASE_DIR ${PROJECT_SOURCE_DIR})
    list(APPEND data_abs ${f_abs})
  endforeach()

  if(TARGET aerolin)
    if(AM_OUTPUT_DIR)
      set(outdir ${AM_OUTPUT_DIR})
    else()
      set(outdir ${CMAKE_CURRENT_BINARY_DIR}/aerolin_models/${name})
    endif()
    add_custom_command(
      OUTPUT ${outdir}/${name}.c ${outdir}/${name}.h ${outdir}/aerolin_model.h
      COMMAND ${CMAKE_COMMAND} -E make_directory ${outdir}
      COMMAND aerolin gen ${model_rel} -o ${outdir} ${AM_GEN_ARGS}
      WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
      DEPENDS aerolin ${model_abs} ${AEROLIN_TEMPLATES} ${data_abs}
      COMMENT "aerolin: generating ${name} from ${model_rel}"
      VERBATIM)
  else()
    set(outdir ${AEROLIN_GENERATED_DIR})
    if(NOT EXISTS ${outdir}/${name}.c)
      message(FATAL_ERROR "aerolin_add_model(${name}): no generator and no ${outdir}/${name}.c")
    endif()
  endif()

  add_library(${name}_model STATIC ${outdir}/${name}.c)
  target_include_directories(${name}_model PUBLIC ${outdir})
  set_target_properties(${name}_model PROPERTIES C_STANDARD 99 C_EXTENSIONS OFF
                        POSITION_INDEPENDENT_CODE ON)
  target_compile_options(${name}_model PRIVATE -Werror)
  target_link_libraries(${name}_model PUBLIC m)

  set(main_c ${CMAKE_CURRENT_BINARY_DIR}/aerolin_models/${name}_check_main.c)
  file(CONFIGURE OUTPUT ${main_c} CONTENT
"/* ${name}_check_main.c - build-time derivative check for model ${name} (made by CMake). */
#include \"${name}.h\"
#include \"aerolin.h\"
int main(int argc, char **argv) { return aerolin_check_main(&${name}_model, argc, argv); }
")
  add_executable(${name}_check ${main_c})
  target_link_libraries(${name}_check PRIVATE ${name}_model aerolin_rt)

  if(NOT AM_NO_BUILD_CHECK)
    set(stamp ${CMAKE_CURRENT_BINARY_DIR}/aerolin_models/${name}.checked)
    add_custom_command(
      OUTPUT ${stamp}
      COMMAND ${name}_check ${AM_CHECK_ARGS}
      COMMAND ${CMAKE_COMMAND} -E touch ${stamp}
      DEPENDS ${name}_check
      COMMENT "aerolin: checking symbolic against numeric derivatives of ${name}"
      VERBATIM)
    add_custom_target(${name}_derivatives_checked ALL DEPENDS ${stamp})
  endif()
  if(AEROLIN_BUILD_TESTS)
    add_test(NAME ${name}_check COMMAND ${name}_check ${AM_CHECK_ARGS})
  endif()
endfunction()
