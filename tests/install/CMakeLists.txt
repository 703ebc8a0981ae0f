# tests/install - aerolin from a user's own project: `cmake --install` into a temporary prefix, then
# examples/glider built against that prefix only (find_package, and pkg-config + `aerolin gen`), the
# rebuild rules (model, CSV via the depfile, DATA), the shared runtime and aerolin.pc, and
# add_subdirectory() use. The tests run against the already-built tree (ctest after the build).
if(NOT TARGET aerolin)
  message(STATUS "aerolin: no generator, the install tests are not registered")
  return()
endif()
# Under AEROLIN_SANITIZE the installed command and runtime carry ASan/UBSan, and every out-of-tree
# program linking them would need the same flags and runtime libraries; the sanitizer job checks
# aerolin's own code, which these tests do not add to, so they are not registered there.
if(AEROLIN_SANITIZE)
  return()
endif()
find_package(Python3 COMPONENTS Interpreter)
find_program(AEROLIN_MAKE make)
find_program(AEROLIN_READELF readelf)
if(NOT Python3_Interpreter_FOUND OR NOT AEROLIN_MAKE OR NOT AEROLIN_READELF)
  message(STATUS "aerolin: python3, make or readelf missing; the install tests are not registered")
  return()
endif()

set(work ${CMAKE_CURRENT_BINARY_DIR}/work)
set(driver ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/install_test.py)
add_test(NAME install_prefix COMMAND ${driver} install ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${work})
set_tests_properties(install_prefix PROPERTIES FIXTURES_SETUP aerolin_installed)
foreach(t package pkgconfig data)
  add_test(NAME install_${t} COMMAND ${driver} ${t} ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${work})
  set_tests_properties(install_${t} PROPERTIES FIXTURES_REQUIRED aerolin_installed TIMEOUT 1500)
endforeach()
add_test(NAME install_runtime COMMAND ${driver} runtime ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${work}
                                      ${PROJECT_VERSION} ${AEROLIN_SOVERSION})
set_tests_properties(install_runtime PROPERTIES FIXTURES_REQUIRED aerolin_installed)
# add_subdirectory() needs no install.
add_test(NAME install_subdirectory COMMAND ${driver} subdir ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${work})
set_tests_properties(install_subdirectory PROPERTIES TIMEOUT 600)
# The Python module from the installed prefix, with Debian's python3 (numpy; tests/python says why that one).
find_program(AEROLIN_NUMPY_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(AEROLIN_NUMPY_PYTHON)
  add_test(NAME install_python COMMAND ${driver} python ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${work}
                                       ${AEROLIN_NUMPY_PYTHON})
  set_tests_properties(install_python PROPERTIES FIXTURES_REQUIRED aerolin_installed SKIP_RETURN_CODE 77)
endif()
