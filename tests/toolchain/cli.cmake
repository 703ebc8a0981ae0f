# cli.cmake - end-to-end tests of the aerolin command line (help, gen errors, linearize, check).
file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT}/bad)
set(failures 0)

function(run name expect_rc)
  execute_process(COMMAND ${ARGN} WORKING_DIRECTORY ${SRC}
                  OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc)
  set(last_out "${out}" PARENT_SCOPE)
  set(last_err "${err}" PARENT_SCOPE)
  if((expect_rc STREQUAL "nonzero" AND rc EQUAL 0) OR
     (NOT expect_rc STREQUAL "nonzero" AND NOT rc EQUAL expect_rc))
    message(SEND_ERROR "${name}: exit status ${rc}, expected ${expect_rc}\n${out}\n${err}")
  else()
    message(STATUS "ok: ${name}")
  endif()
endfunction()

function(expect_in name needle haystack)
  string(FIND "${haystack}" "${needle}" at)
  if(at EQUAL -1)
    message(SEND_ERROR "${name}: expected to find '${needle}' in:\n${haystack}")
  endif()
endfunction()

run(help 0 ${AEROLIN} --help)
expect_in(help "linearize" "${last_out}")
foreach(cmd gen linearize check)
  run(help_${cmd} 0 ${AEROLIN} ${cmd} --help)
  expect_in(help_${cmd} "usage: aerolin ${cmd}" "${last_out}")
endforeach()
run(no_args 2 ${AEROLIN})
run(unknown_command 2 ${AEROLIN} fly)

# A model with errors: compiler-style diagnostics, exit 1, nothing written.
run(gen_bad 1 ${AEROLIN} gen tests/toolchain/bad.aero -o ${OUT}/bad)
expect_in(gen_bad "tests/toolchain/bad.aero:7:17: error: unknown symbol 'CLa'" "${last_err}")
file(GLOB written ${OUT}/bad/*)
if(written)
  message(SEND_ERROR "gen_bad: files were written: ${written}")
endif()

# linearize in JSON, checked by an independent reader.
run(linearize_json 0 ${AEROLIN} linearize models/navion.aero --point reference --format json)
file(WRITE ${OUT}/navion.json "${last_out}")
run(linearize_mass 0 ${AEROLIN} linearize models/navion.aero --format json --set m=95)
file(WRITE ${OUT}/navion_m95.json "${last_out}")
run(json_contents 0 python3 ${TC}/check_json.py ${OUT}/navion.json ${OUT}/navion_m95.json)
message("${last_out}")

run(linearize_text 0 ${AEROLIN} linearize models/navion.aero)
expect_in(linearize_text "M_wdot" "${last_out}")
run(linearize_unknown_set nonzero ${AEROLIN} linearize models/navion.aero --set nosuch=1)
expect_in(linearize_unknown_set "nosuch" "${last_err}")
run(linearize_unknown_point nonzero ${AEROLIN} linearize models/navion.aero --point nowhere)
expect_in(linearize_unknown_point "nowhere" "${last_err}")

run(check 0 ${AEROLIN} check models/navion.aero)
