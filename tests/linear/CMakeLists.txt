# tests/linear - linear analysis (runtime/src: expm, lsim, response, tf): closed forms, hand derivations, scipy.
add_executable(linear_expm test_expm.c)
target_link_libraries(linear_expm PRIVATE aerolin_rt aerolin_testkit PkgConfig::LAPACKE m)
add_test(NAME linear_expm COMMAND linear_expm ${CMAKE_CURRENT_BINARY_DIR}/expm_random.txt)

# The independent references: numpy and scipy through AEROLIN_CLIENT_PYTHON (the root
# CMakeLists.txt). A missing numpy is a skip (77), never a pass; on CI it is installed.
set(AEROLIN_SCIPY_PYTHON ${AEROLIN_CLIENT_PYTHON})
if(AEROLIN_SCIPY_PYTHON)
  add_test(NAME linear_expm_scipy
           COMMAND ${AEROLIN_SCIPY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_expm_scipy.py
                   ${CMAKE_CURRENT_BINARY_DIR}/expm_random.txt)
  set_tests_properties(linear_expm_scipy PROPERTIES DEPENDS linear_expm SKIP_RETURN_CODE 77)
endif()

add_executable(linear_tf test_tf.c)
target_link_libraries(linear_tf PRIVATE aerolin_rt aerolin_testkit PkgConfig::LAPACKE m)
add_test(NAME linear_tf COMMAND linear_tf ${CMAKE_CURRENT_BINARY_DIR}/tf_random.txt)
if(AEROLIN_SCIPY_PYTHON)
  add_test(NAME linear_tf_scipy
           COMMAND ${AEROLIN_SCIPY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_tf_scipy.py
                   ${CMAKE_CURRENT_BINARY_DIR}/tf_random.txt)
  set_tests_properties(linear_tf_scipy PROPERTIES DEPENDS linear_tf SKIP_RETURN_CODE 77)
endif()

add_executable(linear_response test_response.c)
target_link_libraries(linear_response PRIVATE aerolin_rt aerolin_testkit m)
add_test(NAME linear_response COMMAND linear_response ${CMAKE_CURRENT_BINARY_DIR}/response_step.txt)
if(AEROLIN_SCIPY_PYTHON)
  add_test(NAME linear_response_scipy
           COMMAND ${AEROLIN_SCIPY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_response_scipy.py
                   ${CMAKE_CURRENT_BINARY_DIR}/response_step.txt)
  set_tests_properties(linear_response_scipy PROPERTIES DEPENDS linear_response SKIP_RETURN_CODE 77)
endif()

# `aerolin tf` and `aerolin response` end to end against numpy/scipy on linearize's matrices.
if(TARGET aerolin AND AEROLIN_SCIPY_PYTHON)
  foreach(t tf response errors octave)
    add_test(NAME linear_cli_${t}
             COMMAND ${AEROLIN_SCIPY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli_linear_test.py
                     $<TARGET_FILE:aerolin> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli_${t} ${t})
    set_tests_properties(linear_cli_${t} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 ENVIRONMENT
      "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/lsan.supp:print_suppressions=0")
  endforeach()
endif()
