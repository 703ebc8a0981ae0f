# generator/ - aerolin_gen, the model-to-C generator as a library (GPL-2.0+: it links GiNaC).
# One folder per stage, in data-path order; driver.c runs them (see docs/architecture.md):
#   ginac/ -> base/ -> front/ -> core/ -> back/ ; explain/ is the formula report beside back/.
set(AEROLIN_GEN_STAGES ginac base front core back explain)
set(AEROLIN_GEN_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/driver.c)
foreach(stage ${AEROLIN_GEN_STAGES})
  file(GLOB stage_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${stage}/*.c
                                           ${CMAKE_CURRENT_SOURCE_DIR}/${stage}/*.cpp)
  list(APPEND AEROLIN_GEN_SOURCES ${stage_sources})
endforeach()
add_library(aerolin_gen STATIC ${AEROLIN_GEN_SOURCES})
# Headers are named from here ("front/front.h", "core/dag.h"), so an include says which stage it uses.
target_include_directories(aerolin_gen PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(aerolin_gen PUBLIC PkgConfig::GINAC PkgConfig::NETTLE PkgConfig::LIBXML2 m)
