# runtime/ - aerolin_rt, the library generated models link against (MIT, no GiNaC): workspaces,
# linearisation, numeric checks, trim, axes, modes, reports. One public header: include/aerolin.h.
#
# Two libraries from the same objects (compiled once, position-independent):
#   aerolin_rt         static; what aerolin's own tests, the command and the bundled models link
#                      (in the tree it is also aerolin::aerolin_rt and aerolin::aerolin_rt_static)
#   aerolin_rt_shared  shared, OUTPUT_NAME aerolin_rt (libaerolin_rt.so.VERSION, SONAME below);
#                      installed as aerolin::aerolin_rt, the default of find_package and pkg-config
# Installed by cmake/AerolinInstall.cmake.
file(GLOB AEROLIN_RT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.c)
add_library(aerolin_rt STATIC ${AEROLIN_RT_SOURCES})
# The shared library links the static one's objects: one compilation, one set of flags.
add_library(aerolin_rt_shared SHARED $<TARGET_OBJECTS:aerolin_rt>)
add_dependencies(aerolin_rt_shared aerolin_rt)
foreach(rt aerolin_rt aerolin_rt_shared)
  # aerolin.h includes aerolin_model.h, the descriptor ABI of templates/; installed side by side.
  target_include_directories(${rt} PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                          $<BUILD_INTERFACE:${AEROLIN_TEMPLATE_DIR}>
                                          $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/aerolin>)
  # LAPACKE/OpenBLAS are the runtime's own business: nothing of them is in aerolin.h.
  target_link_libraries(${rt} PRIVATE PkgConfig::LAPACKE PkgConfig::OPENBLAS m)
  # libmatio writes the .mat exports (export_mat.c); nothing of it is in aerolin.h either.
  target_link_libraries(${rt} PRIVATE PkgConfig::MATIO)
  # SUNDIALS' CVODE integrates the simulation (sim*.c); aerolin.h names none of its types.
  target_link_libraries(${rt} PRIVATE aerolin::sundials)
  # OpenMP runs a sweep's lines in parallel (sweep_run.c); aerolin.h names nothing of it.
  target_link_libraries(${rt} PRIVATE OpenMP::OpenMP_C)
endforeach()
set_target_properties(aerolin_rt PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME aerolin_rt_static)
set_target_properties(aerolin_rt_shared PROPERTIES OUTPUT_NAME aerolin_rt EXPORT_NAME aerolin_rt
                      VERSION ${PROJECT_VERSION} SOVERSION ${AEROLIN_SOVERSION})
# In the tree the names a user project links are aliases; the static library, so aerolin's own
# programs (and a project that add_subdirectory()s aerolin) need no runtime path.
add_library(aerolin::aerolin_rt ALIAS aerolin_rt)
add_library(aerolin::aerolin_rt_static ALIAS aerolin_rt)
add_library(aerolin::aerolin_rt_shared ALIAS aerolin_rt_shared)
