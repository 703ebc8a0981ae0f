# tests/backend/CMakeLists.txt - back-end tests: DAG, CSE, printer, templates, units, emitted files, generated C.
if(NOT AEROLIN_HAVE_GENERATOR)
  message(STATUS "aerolin: no generator (GiNaC/nettle missing), back-end tests skipped")
  return()
endif()

set(be_gen_dir ${CMAKE_CURRENT_BINARY_DIR}/gen)
# Under AEROLIN_SANITIZE, GiNaC/CLN's own allocations at exit are not leaks of ours.
set(be_env "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0")

# Unit tests of the passes, in process.
add_executable(backend_unit test_backend.c)
target_link_libraries(backend_unit PRIVATE aerolin_gen)
add_test(NAME backend_unit COMMAND backend_unit)
set_tests_properties(backend_unit PROPERTIES ENVIRONMENT "${be_env}")

# A driver running aero_generate() (with heap jitter for the determinism test).
add_executable(backend_gen be_gen.c)
target_link_libraries(backend_gen PRIVATE aerolin_gen)

# Generation as a process: determinism across processes, rewrite rules, atomicity.
add_executable(backend_emit test_emit.c)
target_link_libraries(backend_emit PRIVATE PkgConfig::NETTLE)
add_test(NAME backend_emit
         COMMAND backend_emit $<TARGET_FILE:backend_gen> ${AEROLIN_TEMPLATE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/emit_scratch
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(backend_emit PROPERTIES ENVIRONMENT "${be_env}")

# Generated code, made at build time (model names relative to the source tree,
# as a user would give them).
function(backend_generate out_name model)
  set(dir ${be_gen_dir}/${out_name})
  get_filename_component(base ${model} NAME_WE)
  add_custom_command(
    OUTPUT ${dir}/${base}.c ${dir}/${base}.h ${dir}/aerolin_model.h
    COMMAND ${CMAKE_COMMAND} -E make_directory ${dir}
    COMMAND ${CMAKE_COMMAND} -E env ${be_env}
            $<TARGET_FILE:backend_gen> ${model} ${dir} ${AEROLIN_TEMPLATE_DIR} ${ARGN}
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    DEPENDS backend_gen ${PROJECT_SOURCE_DIR}/${model} ${AEROLIN_TEMPLATES}
    COMMENT "backend tests: generating ${out_name} from ${model}"
    VERBATIM)
endfunction()
backend_generate(toy tests/backend/toy.aero --eval)
backend_generate(toy_perturbed tests/backend/toy.aero --eval --perturb b_c=0.01)
backend_generate(navion models/navion.aero)
backend_generate(bare tests/backend/bare.aero)

# The generated toy against hand-derived values; and with an injected fault,
# which must show in jac and eval only.
add_executable(backend_toy test_toy.c ${be_gen_dir}/toy/toy.c)
target_include_directories(backend_toy PRIVATE ${be_gen_dir}/toy)
target_link_libraries(backend_toy PRIVATE m)
add_test(NAME backend_toy COMMAND backend_toy)

add_executable(backend_toy_perturbed test_toy.c ${be_gen_dir}/toy_perturbed/toy.c)
target_include_directories(backend_toy_perturbed PRIVATE ${be_gen_dir}/toy_perturbed)
target_compile_definitions(backend_toy_perturbed PRIVATE TOY_PERTURBED)
target_link_libraries(backend_toy_perturbed PRIVATE m)
add_test(NAME backend_toy_perturbed COMMAND backend_toy_perturbed)

# The generated C is strict C99 for gcc and clang, and its header is C++-clean.
add_custom_target(backend_generated ALL
  DEPENDS ${be_gen_dir}/toy/toy.c ${be_gen_dir}/navion/navion.c ${be_gen_dir}/bare/bare.c)
set(strict -std=c99 -O2 -Wall -Wextra -Wpedantic -Werror -c)
find_program(BE_GCC gcc)
find_program(BE_CLANG clang)
foreach(cc_name GCC CLANG)
  string(TOLOWER ${cc_name} lower)
  if(BE_${cc_name})
    foreach(m toy navion bare)
      add_test(NAME backend_compile_${lower}_${m}
               COMMAND ${BE_${cc_name}} ${strict} ${be_gen_dir}/${m}/${m}.c
                       -o ${CMAKE_CURRENT_BINARY_DIR}/${m}_${lower}.o)
    endforeach()
  else()
    message(WARNING "aerolin: ${lower} not found, backend_compile_${lower}_* not registered")
  endif()
endforeach()
find_program(BE_GXX g++)
if(BE_GXX)
  add_test(NAME backend_header_cxx
           COMMAND ${BE_GXX} -std=c++11 -Wall -Wextra -Wpedantic -Werror -fsyntax-only
                   -x c++ ${be_gen_dir}/toy/toy.h)
endif()
