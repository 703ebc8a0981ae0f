# tests/shim - the GiNaC shim, the chain-rule differentiation pass and the derivative names.
if(NOT TARGET aerolin_gen)
  return()
endif()
foreach(t funcs diff)
  add_executable(shim_${t} test_shim_${t}.c)
  target_link_libraries(shim_${t} PRIVATE aerolin_gen)
  add_test(NAME shim_${t} COMMAND shim_${t})
  # Leaks inside GiNaC's own error paths are suppressed; leaks in our code still fail the test.
  set_tests_properties(shim_${t} PROPERTIES
    ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0")
endforeach()
