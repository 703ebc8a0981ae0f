# AerolinModel.cmake - aerolin_add_model(): generate C from a model, compile it, check its derivatives.
#
#   aerolin_add_model(<target> MODEL <file.aero> [NAME <model_name>] [DATA <files>...]
#                     [OUTPUT_DIR <dir>] [GEN_ARGS <args>...] [CHECK_ARGS <args>...] [NO_BUILD_CHECK])
#
# Creates
#   <target>_model  static library with the generated C; its include directory has <model_name>.h
#                   (and aerolin_model.h); links the math library
#   <target>_check  program comparing symbolic and numeric Jacobians at every operating point and at
#                   random points around them, linked with the runtime; it runs as part of the build
#                   (the build fails on a mismatch) unless NO_BUILD_CHECK, and is a CTest test in
#                   aerolin's own tree
# <target> is any name; <model_name> is the name of the file's `model` statement, which names the
# generated files and the C symbols (<model_name>_model, <model_name>_f, ...). Without NAME it is
# read from the model file at configure time (and CMake reconfigures when the file changes).
# Relative MODEL, DATA and OUTPUT_DIR are relative to the calling CMakeLists.txt's directory; the
# generator runs there, so the banner names the model relative to it (no absolute path: the output
# is byte-reproducible). Default OUTPUT_DIR: <current binary dir>/aerolin_models/<target>.
#
# Regeneration: `aerolin gen --depfile` lists the model, every CSV and DAVE-ML file the generator
# read and the templates (add_custom_command DEPFILE); the command itself and the DATA files are
# explicit dependencies as well. docs/cmake.md describes the three ways to use it: in aerolin's own
# tree, after find_package(aerolin), and after add_subdirectory(aerolin). Without a generator (aerolin
# built without GiNaC, in its own tree) the committed generated/<model_name>.c is compiled instead.
cmake_policy(VERSION 3.20)
# Paths in the depfile are absolute; NEW is the behaviour of 3.20+ (recorded with the function below).
cmake_policy(SET CMP0116 NEW)

# Where the templates and the committed models are, kept as global properties: the function is
# global, and a project may call it from any directory (variables stop at directory scopes).
if(DEFINED AEROLIN_TEMPLATE_DIR)
  set_property(GLOBAL PROPERTY AEROLIN_TEMPLATE_DIR ${AEROLIN_TEMPLATE_DIR})
endif()
if(DEFINED AEROLIN_GENERATED_DIR)
  set_property(GLOBAL PROPERTY AEROLIN_GENERATED_DIR ${AEROLIN_GENERATED_DIR})
endif()
get_property(_aerolin_template_dir GLOBAL PROPERTY AEROLIN_TEMPLATE_DIR)
if(NOT _aerolin_template_dir)
  message(FATAL_ERROR "AerolinModel.cmake: no template directory. Use it through find_package(aerolin) "
                      "or add_subdirectory(<aerolin source>), not by include() alone.")
endif()
# The templates, for the rules of aerolin's own tests, in its tree only (the depfile covers
# aerolin_add_model's; a user's build need not re-check a glob of the installed templates).
if(DEFINED AEROLIN_GENERATED_DIR)
  file(GLOB AEROLIN_TEMPLATES CONFIGURE_DEPENDS ${_aerolin_template_dir}/*)
endif()

# The first `model NAME` statement of a model file, in out_var; a FATAL_ERROR naming the file
# (and the NAME argument) if there is none.
function(_aerolin_model_name target model_abs out_var)
  if(NOT EXISTS ${model_abs} OR IS_DIRECTORY ${model_abs})
    message(FATAL_ERROR "aerolin_add_model(${target}): MODEL file '${model_abs}' does not exist")
  endif()
  file(STRINGS ${model_abs} lines REGEX "^[ \t]*model[ \t]")
  foreach(line IN LISTS lines)
    if(line MATCHES "^[ \t]*model[ \t]+([A-Za-z][A-Za-z0-9_]*)([ \t\"#]|$)")
      set(${out_var} ${CMAKE_MATCH_1} PARENT_SCOPE)
      return()
    endif()
  endforeach()
  message(FATAL_ERROR "aerolin_add_model(${target}): found no 'model NAME \"description\"' statement in "
                      "'${model_abs}' to name the generated files; give the name with NAME <model_name>")
endfunction()

# The generator's rule: DIR/<model_name>.c (first: the depfile's target), <model_name>.h and
# aerolin_model.h. `aerolin gen` keeps the mtime of a file whose content does not change; Ninja
# handles that (restat: what depends on an unchanged file is not rebuilt), but Make would rerun a
# rule whose output stays older than its inputs on every build, so there the outputs are touched.
function(_aerolin_generate_rule target name model_abs model_rel outdir data_abs gen_args)
  get_property(template_dir GLOBAL PROPERTY AEROLIN_TEMPLATE_DIR)
  set(outputs ${outdir}/${name}.c ${outdir}/${name}.h ${outdir}/aerolin_model.h)
  set(touch "")
  if(NOT CMAKE_GENERATOR MATCHES "Ninja")
    set(touch COMMAND ${CMAKE_COMMAND} -E touch ${outputs})
  endif()
  add_custom_command(
    OUTPUT ${outputs}
    COMMAND $<TARGET_FILE:aerolin::aerolin> gen ${model_rel} -o ${outdir} --depfile ${outdir}/${name}.d
            --templates ${template_dir} ${gen_args}
    ${touch}
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
    DEPENDS aerolin::aerolin ${model_abs} ${data_abs}
    DEPFILE ${outdir}/${name}.d
    COMMENT "aerolin: generating ${target} (model ${name}) from ${model_rel}"
    VERBATIM)
endfunction()

function(aerolin_add_model target)
  cmake_parse_arguments(PARSE_ARGV 1 AM "NO_BUILD_CHECK" "MODEL;NAME;OUTPUT_DIR" "DATA;GEN_ARGS;CHECK_ARGS")
  if(NOT target MATCHES "^[A-Za-z0-9_.+-]+$")
    message(FATAL_ERROR "aerolin_add_model(${target}): the target name may hold only letters, digits and _ . + -")
  endif()
  if(AM_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "aerolin_add_model(${target}): unknown argument(s) '${AM_UNPARSED_ARGUMENTS}' "
                        "(known: MODEL NAME DATA OUTPUT_DIR GEN_ARGS CHECK_ARGS NO_BUILD_CHECK)")
  endif()
  foreach(kw IN LISTS AM_KEYWORDS_MISSING_VALUES)
    message(FATAL_ERROR "aerolin_add_model(${target}): ${kw} needs a value")
  endforeach()
  if(NOT AM_MODEL)
    message(FATAL_ERROR "aerolin_add_model(${target}): MODEL <file.aero> is required")
  endif()
  foreach(t ${target}_model ${target}_check)
    if(TARGET ${t})
      message(FATAL_ERROR "aerolin_add_model(${target}): a target '${t}' already exists; choose another name")
    endif()
  endforeach()
  get_filename_component(model_abs ${AM_MODEL} ABSOLUTE BASE_DIR ${CMAKE_CURRENT_SOURCE_DIR})
  if(NOT EXISTS ${model_abs} OR IS_DIRECTORY ${model_abs})
    message(FATAL_ERROR "aerolin_add_model(${target}): MODEL '${AM_MODEL}' is not a file "
                        "(looked for ${model_abs}; relative names are relative to ${CMAKE_CURRENT_SOURCE_DIR})")
  endif()
  if(AM_NAME)
    if(NOT AM_NAME MATCHES "^[A-Za-z][A-Za-z0-9_]*$")
      message(FATAL_ERROR "aerolin_add_model(${target}): NAME '${AM_NAME}' is not a model name (an identifier)")
    endif()
    set(name ${AM_NAME})
  else()
    _aerolin_model_name(${target} ${model_abs} name)
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${model_abs})
  endif()
  # Named relative to the caller's directory, so the banner has no absolute path.
  file(RELATIVE_PATH model_rel ${CMAKE_CURRENT_SOURCE_DIR} ${model_abs})
  set(data_abs "")
  foreach(f IN LISTS AM_DATA)
    get_filename_component(f_abs ${f} ABSOLUTE BASE_DIR ${CMAKE_CURRENT_SOURCE_DIR})
    if(NOT EXISTS ${f_abs})
      message(FATAL_ERROR "aerolin_add_model(${target}): DATA file '${f}' does not exist (looked for ${f_abs})")
    endif()
    list(APPEND data_abs ${f_abs})
  endforeach()

  if(TARGET aerolin::aerolin)
    if(AM_OUTPUT_DIR)
      get_filename_component(outdir ${AM_OUTPUT_DIR} ABSOLUTE BASE_DIR ${CMAKE_CURRENT_SOURCE_DIR})
    else()
      set(outdir ${CMAKE_CURRENT_BINARY_DIR}/aerolin_models/${target})
    endif()
    _aerolin_generate_rule(${target} ${name} ${model_abs} ${model_rel} ${outdir} "${data_abs}" "${AM_GEN_ARGS}")
  else()
    get_property(outdir GLOBAL PROPERTY AEROLIN_GENERATED_DIR)
    if(NOT outdir OR NOT EXISTS ${outdir}/${name}.c)
      message(FATAL_ERROR "aerolin_add_model(${target}): no generator (target aerolin::aerolin; aerolin "
                          "was built or installed without GiNaC) and no committed '${outdir}/${name}.c' for "
                          "model '${name}' of ${AM_MODEL}")
    endif()
  endif()

  add_library(${target}_model STATIC ${outdir}/${name}.c)
  target_include_directories(${target}_model PUBLIC ${outdir})
  set_target_properties(${target}_model PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF
                        POSITION_INDEPENDENT_CODE ON)
  target_compile_options(${target}_model PRIVATE -Werror)
  target_link_libraries(${target}_model PUBLIC m)

  set(main_c ${CMAKE_CURRENT_BINARY_DIR}/aerolin_models/${target}_check_main.c)
  file(CONFIGURE OUTPUT ${main_c} CONTENT
"/* ${target}_check_main.c - build-time derivative check for model ${name} (made by CMake). */
#include \"${name}.h\"
#include \"aerolin.h\"
int main(int argc, char **argv) { return aerolin_check_main(&${name}_model, argc, argv); }
")
  add_executable(${target}_check ${main_c})
  target_link_libraries(${target}_check PRIVATE ${target}_model aerolin::aerolin_rt)

  if(NOT AM_NO_BUILD_CHECK)
    set(stamp ${CMAKE_CURRENT_BINARY_DIR}/aerolin_models/${target}.checked)
    add_custom_command(
      OUTPUT ${stamp}
      COMMAND ${target}_check ${AM_CHECK_ARGS}
      COMMAND ${CMAKE_COMMAND} -E touch ${stamp}
      DEPENDS ${target}_check
      COMMENT "aerolin: checking symbolic against numeric derivatives of ${target} (model ${name})"
      VERBATIM)
    add_custom_target(${target}_derivatives_checked ALL DEPENDS ${stamp})
  endif()
  if(AEROLIN_BUILD_TESTS)
    add_test(NAME ${target}_check COMMAND ${target}_check ${AM_CHECK_ARGS})
  endif()
endfunction()
