# tests/python - the Python module python/aerolin (ctypes over libaerolin_rt and `aerolin compile`), run with
# Debian's /usr/bin/python3, which has python3-numpy and python3-scipy (a `python3` found first on PATH may be
# another interpreter without them). Each test compares the module with the CLI's own output
# (python_test.py); a missing numpy (or scipy, for the tests that use it) skips with code 77.
if(NOT TARGET aerolin)
  return()
endif()
# Under AEROLIN_SANITIZE libaerolin_rt.so carries ASan, which an uninstrumented Python cannot dlopen (the ASan
# runtime must be loaded first); the module adds no C of its own, so the sanitizer job has nothing to check here.
if(AEROLIN_SANITIZE)
  return()
endif()
if(NOT AEROLIN_CLIENT_PYTHON)
  message(STATUS "aerolin: no python3; the Python module tests are not registered")
  return()
endif()
set(AEROLIN_NUMPY_PYTHON ${AEROLIN_CLIENT_PYTHON}) # the root CMakeLists.txt's Debian python3
foreach(t layout linearize modes errors compile simulate docs)
  add_test(NAME python_${t}
           COMMAND ${AEROLIN_NUMPY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/python_test.py ${t} $<TARGET_FILE:aerolin>
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/${t})
  # The runtime the module loads is the build tree's shared one, found next to the aerolin executable.
  set_tests_properties(python_${t} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600 LABELS python)
endforeach()
