# tests/shim - the GiNaC shim, the chain-rule differentiation pass and the derivative names.
if(NOT TARGET aerolin_gen)
  return()
endif()
foreach(t funcs diff)
  add_executable(shim_${t} test_shim_${t}.c)
  target_link_libraries(shim_${t} PRIVATE aerolin_gen)
  add_test(NAME shim_${t} COMMAND shim_${t})
endforeach()
