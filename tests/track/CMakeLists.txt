# tests/track - mode tracking across sweeps (runtime/src/track*.c) and the nondimensional scales.
#   track_unit    synthetic systems with closed-form answers: a frequency crossing (ids follow the
#                 eigenvectors), two real roots coalescing into a pair and the reverse split, reals
#                 that approach without meeting, a hesitant classifier (one id, the branch name
#                 rule), continuity lost at every step, a failed point, an allocator hook, the
#                 scales against hand-computed factors, bad input
#   track_navion  the generated Navion trimmed level at V = 100..250 ft/s, and 60..660 ft/s where
#                 the classifier hesitates: five branches, one per classical mode, each through
#                 every point, the same walking up or down
#   track_nd_tables  `aerolin modes --format csv`: the nondimensional mode shapes against
#                 hand-computed factors and q = lambda theta
# All run under the sanitizer build too (nothing here needs an uninstrumented library).
# track_internal.h is the runtime's internal header: the tests call the tracker directly.
add_executable(track_unit test_track.c)
target_include_directories(track_unit PRIVATE ${PROJECT_SOURCE_DIR}/runtime/src
                                              ${PROJECT_SOURCE_DIR}/tests/runtime)
target_link_libraries(track_unit PRIVATE aerolin_rt m)
add_test(NAME track_unit COMMAND track_unit)

if(TARGET navion_model)
  add_executable(track_navion test_track_navion.c)
  target_include_directories(track_navion PRIVATE ${PROJECT_SOURCE_DIR}/runtime/src
                                                  ${PROJECT_SOURCE_DIR}/tests/runtime)
  target_link_libraries(track_navion PRIVATE navion_model aerolin_rt m)
  add_test(NAME track_navion COMMAND track_navion)
endif()

# The modes document's mode_nd_* tables (cli/flight_export.c) through the command; plain python3.
find_package(Python3 COMPONENTS Interpreter)
if(TARGET aerolin AND Python3_Interpreter_FOUND)
  add_test(NAME track_nd_tables
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_nd_tables.py
                   $<TARGET_FILE:aerolin> ${PROJECT_SOURCE_DIR}/models/navion.aero)
endif()
