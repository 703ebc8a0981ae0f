# tests/output - all-or-nothing output of `aerolin gen` (generator/back/write.c) and the CLI's messages about it.
if(NOT TARGET aerolin)
  return()
endif()
find_package(Python3 COMPONENTS Interpreter)
if(NOT Python3_Interpreter_FOUND)
  message(STATUS "aerolin: python3 not found; the output tests are not registered")
  return()
endif()
foreach(t conflict interrupted interrupted_other_model stale unchanged concurrent rollback messages verify_location eval)
  add_test(NAME output_${t}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/output_test.py
                   $<TARGET_FILE:aerolin> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/${t} ${t})
  set_tests_properties(output_${t} PROPERTIES TIMEOUT 300)
endforeach()
