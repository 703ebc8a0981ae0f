# tests/trim_limits - a failed trim in flight terms (runtime/src/trim_limits.c): the Navion below the
# speed its lift can carry, a control at its bound, the F-16 beyond a table's last breakpoint, an engine
# state whose der() jumps, and a failure where no flight-terms line applies (the message as before).
# Plain C on the runtime: registered in the sanitizer build as in every other.
if(TARGET aerolin AND TARGET navion_model AND TARGET f16_model)
  aerolin_add_model(trim_limits_powjump MODEL powjump.aero)
  add_executable(trim_limits test_trim_limits.c)
  target_link_libraries(trim_limits PRIVATE navion_model f16_model trim_limits_powjump_model
                        aerolin_rt m)
  target_include_directories(trim_limits PRIVATE ${PROJECT_SOURCE_DIR}/tests/runtime) # rt_test.h
  add_test(NAME trim_limits COMMAND trim_limits)
endif()
