# tests/trim_warm - warm starts with chord steps (aerolin_trim_options.chord) against full Newton on the
# generated Navion and F-16: agreement to the tolerance, far starts, changed problems, the jacobians count.
# Plain C on the runtime: registered in the sanitizer build as in every other.
if(TARGET navion_model AND TARGET f16_model)
  add_executable(trim_warm test_trim_warm.c)
  target_link_libraries(trim_warm PRIVATE navion_model f16_model aerolin_rt m)
  target_include_directories(trim_warm PRIVATE ${PROJECT_SOURCE_DIR}/tests/runtime) # rt_test.h
  add_test(NAME trim_warm COMMAND trim_warm)
endif()
