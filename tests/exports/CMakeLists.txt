# tests/exports - the document writer (aerolin_document_write) and the --format csv|m|mat exports,
# read back by the real clients: C (CSV, matio), Python with numpy/scipy, Octave with control.
add_executable(exports_test_writer test_export_writer.c)
target_include_directories(exports_test_writer PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(exports_test_writer PRIVATE aerolin_rt PkgConfig::MATIO m)
set(work ${CMAKE_CURRENT_BINARY_DIR}/work)
# Writes the sample document in every format into work/ (the fixture of the client tests below).
add_test(NAME exports_writer COMMAND exports_test_writer ${work}/writer)
set_tests_properties(exports_writer PROPERTIES FIXTURES_SETUP exports_sample)

# The clients: AEROLIN_CLIENT_PYTHON (the root CMakeLists.txt: Debian's python3 with numpy, scipy)
# and octave-cli. A missing client makes its tests SKIP (exit 77), never fail: CI installs them all
# (scripts/setup.sh with AEROLIN_TEST_CLIENTS=1).
if(NOT AEROLIN_CLIENT_PYTHON)
  message(STATUS "aerolin: no python3; the export client tests are not registered")
  return()
endif()
set(driver ${AEROLIN_CLIENT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/exports_test.py)
foreach(t sample_python sample_octave)
  add_test(NAME exports_${t} COMMAND ${driver} ${t} ${work}/writer)
  set_tests_properties(exports_${t} PROPERTIES FIXTURES_REQUIRED exports_sample SKIP_RETURN_CODE 77
                       TIMEOUT 300)
endforeach()

# The aerolin command's --format csv|m|mat on the Navion, against its own JSON report.
if(NOT TARGET aerolin)
  return()
endif()
foreach(t octave_m octave_mat octave_trim python atomic)
  add_test(NAME exports_cli_${t}
           COMMAND ${driver} cli $<TARGET_FILE:aerolin> ${PROJECT_SOURCE_DIR} ${work}/cli_${t} ${t})
  set_tests_properties(exports_cli_${t} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 1500)
endforeach()
