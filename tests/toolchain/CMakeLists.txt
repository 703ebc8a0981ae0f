# tests/toolchain: the command line, committed generated/ files, and the build-time check catching a wrong derivative.
if(NOT TARGET aerolin)
  return()
endif()
set(tc ${CMAKE_CURRENT_SOURCE_DIR})

# generated/ must be exactly what the generator writes today.
add_test(NAME toolchain_golden_generated
  COMMAND ${CMAKE_COMMAND} -DAEROLIN=$<TARGET_FILE:aerolin> -DSRC=${PROJECT_SOURCE_DIR}
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/golden -DMODELS=navion,b747_fc2,f16 -P ${tc}/golden.cmake)

# A deliberately wrong derivative (M_w off by 1e-3) must make the derivative check fail, by name.
set(pdir ${CMAKE_CURRENT_BINARY_DIR}/perturbed)
add_custom_command(OUTPUT ${pdir}/navion.c ${pdir}/navion.h
  COMMAND ${CMAKE_COMMAND} -E make_directory ${pdir}
  COMMAND aerolin gen models/navion.aero -o ${pdir} --perturb M_w=1e-3
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  DEPENDS aerolin ${PROJECT_SOURCE_DIR}/models/navion.aero ${AEROLIN_TEMPLATES} VERBATIM)
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/perturbed_main.c CONTENT
"/* perturbed_main.c - derivative check of a Navion whose M_w is deliberately wrong. */
#include \"navion.h\"
#include \"aerolin.h\"
int main(int argc, char **argv) { return aerolin_check_main(&navion_model, argc, argv); }
")
add_executable(toolchain_perturbed_check ${CMAKE_CURRENT_BINARY_DIR}/perturbed_main.c ${pdir}/navion.c)
target_include_directories(toolchain_perturbed_check PRIVATE ${pdir})
target_link_libraries(toolchain_perturbed_check PRIVATE aerolin_rt)
add_test(NAME toolchain_check_catches_wrong_derivative
  COMMAND ${CMAKE_COMMAND} -DPROG=$<TARGET_FILE:toolchain_perturbed_check> -DEXPECT=M_w
          -P ${tc}/expect_failure.cmake)

# The command line.
add_test(NAME toolchain_cli
  COMMAND ${CMAKE_COMMAND} -DAEROLIN=$<TARGET_FILE:aerolin> -DSRC=${PROJECT_SOURCE_DIR}
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli -DTC=${tc} -P ${tc}/cli.cmake)
set_tests_properties(toolchain_cli PROPERTIES TIMEOUT 1500)
# --perturb reads its amount with the command line's one decimal grammar: hex is refused.
add_test(NAME toolchain_perturb_amount_grammar
         COMMAND aerolin gen ${PROJECT_SOURCE_DIR}/models/navion.aero -o ${CMAKE_CURRENT_BINARY_DIR}
                 --perturb M_w=0x10)
set_tests_properties(toolchain_perturb_amount_grammar PROPERTIES
                     PASS_REGULAR_EXPRESSION "bad --perturb amount '0x10'")
