# tests/command - the `aerolin` command itself (cli/main.c, cli/paths.c): `aerolin help [COMMAND]`,
# the libc-only dispatcher and its helpers, and the relocatable layout (templates and helpers found
# relative to the real executable, $AEROLIN_TEMPLATES, the error naming what was searched).
if(NOT TARGET aerolin)
  return()
endif()
find_package(Python3 COMPONENTS Interpreter)
if(NOT Python3_FOUND)
  message(STATUS "aerolin: python3 not found; the command tests are not registered")
  return()
endif()
include(GNUInstallDirs)
foreach(t help dispatcher relocate no_absolute_path)
  add_test(NAME command_${t}
           COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/command_test.py
                   $<TARGET_FILE:aerolin> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/${t} ${t}
                   ${CMAKE_INSTALL_BINDIR} ${CMAKE_INSTALL_LIBEXECDIR} ${CMAKE_INSTALL_DATADIR})
  set_tests_properties(command_${t} PROPERTIES ENVIRONMENT
    "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/lsan.supp:print_suppressions=0")
endforeach()
