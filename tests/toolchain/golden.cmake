# golden.cmake - regenerate every bundled model and require generated/ to match byte for byte.
string(REPLACE "," ";" MODELS "${MODELS}")
file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT})
foreach(m ${MODELS})
  execute_process(COMMAND ${AEROLIN} gen models/${m}.aero -o ${OUT}
                  WORKING_DIRECTORY ${SRC} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "aerolin gen models/${m}.aero failed (${rc})")
  endif()
  foreach(f ${m}.c ${m}.h aerolin_model.h)
    execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${OUT}/${f} ${SRC}/generated/${f}
                    RESULT_VARIABLE diff)
    if(NOT diff EQUAL 0)
      message(FATAL_ERROR "generated/${f} differs from what the generator writes now; "
              "regenerate with: aerolin gen models/${m}.aero -o generated  (then review the diff)")
    endif()
  endforeach()
endforeach()
