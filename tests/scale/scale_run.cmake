# scale_run.cmake - one scale test: write a synthetic model, generate C, compile it strictly with a checker, run the checker.
foreach(v PYTHON SYNTH KIND N AEROLIN CC CHECK OUTDIR NAME)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "scale_run.cmake: ${v} is not set")
  endif()
endforeach()
set(dir ${OUTDIR}/${KIND}_${N})
file(REMOVE_RECURSE ${dir})
file(MAKE_DIRECTORY ${dir})
set(model ${dir}/${NAME}.aero)
execute_process(COMMAND ${PYTHON} ${SYNTH} ${KIND} ${N} ${model} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "synth.py ${KIND} ${N} failed (${rc})")
endif()
execute_process(COMMAND ${AEROLIN} gen ${model} -o ${dir} --stats
                OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc)
message(STATUS "${err}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "aerolin gen of the ${N}-${KIND} model failed (${rc}): ${err}")
endif()
# Strict C99, warnings as errors, no optimisation (the generated code must compile as it is).
execute_process(COMMAND ${CC} -std=c99 -O0 -Wall -Wextra -Wpedantic -Werror
                        -DSCALE_HEADER="${NAME}.h" -DSCALE_N=${N} ${DEFS}
                        -I${dir} ${CHECK} ${dir}/${NAME}.c -lm -o ${dir}/check
                ERROR_VARIABLE err RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the generated ${NAME}.c does not compile (${rc}): ${err}")
endif()
execute_process(COMMAND ${dir}/check OUTPUT_VARIABLE out RESULT_VARIABLE rc)
message(STATUS "${out}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the generated ${NAME} model gives wrong values (${rc}):\n${out}")
endif()
# The generated files are large: keep the disk clean once they passed.
file(REMOVE_RECURSE ${dir})
