# tests/f16 - the bundled F-16 (models/f16.aero) through the CLI: atmosphere, level trims against published and hand-worked values, the derivative check on and off breakpoints, modes.
# The build-time derivative check of the model itself is the test f16_check that
# aerolin_add_model(f16 MODEL models/f16.aero) registers; these tests need only the aerolin program.
if(NOT TARGET aerolin)
  return()
endif()
find_package(Python3 COMPONENTS Interpreter)
if(NOT Python3_Interpreter_FOUND)
  message(STATUS "aerolin: python3 not found; the f16 tests are not registered")
  return()
endif()
foreach(t atmosphere trim_published trim_grid trim_problems check modes)
  if(t STREQUAL "check")
    set(name f16_derivative_check)   # f16_check is the model's own build-time check
  else()
    set(name f16_${t})
  endif()
  add_test(NAME ${name}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/f16_test.py
                   $<TARGET_FILE:aerolin> ${PROJECT_SOURCE_DIR} ${t})
  # A hang guard only, never a speed target: each run compiles the F-16 (3 300 lines of C) and
  # takes 10-20 s here, several times that under the sanitizers on a loaded machine.
  set_tests_properties(${name} PROPERTIES TIMEOUT 1800)
endforeach()
