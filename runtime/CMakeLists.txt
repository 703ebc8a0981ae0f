# runtime/ - aerolin_rt, the library generated models link against (MIT, no GiNaC): workspaces,
# linearisation, numeric checks, trim, axes, modes, reports. One public header: include/aerolin.h.
file(GLOB AEROLIN_RT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.c)
add_library(aerolin_rt STATIC ${AEROLIN_RT_SOURCES})
target_include_directories(aerolin_rt PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include ${AEROLIN_TEMPLATE_DIR})
target_link_libraries(aerolin_rt PUBLIC PkgConfig::LAPACKE PkgConfig::OPENBLAS m)
set_target_properties(aerolin_rt PROPERTIES POSITION_INDEPENDENT_CODE ON)
