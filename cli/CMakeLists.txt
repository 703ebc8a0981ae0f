# cli/ - the `aerolin` command. Its subcommands (aerolin_cli, a library so tests can call them) link
# the generator (aerolin_gen) and the runtime (aerolin_rt); main.c only dispatches.
file(GLOB AEROLIN_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
list(REMOVE_ITEM AEROLIN_CLI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.c)
add_library(aerolin_cli STATIC ${AEROLIN_CLI_SOURCES})
target_include_directories(aerolin_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(aerolin_cli PUBLIC AEROLIN_TEMPLATE_DIR="${AEROLIN_TEMPLATE_DIR}"
                                       PRIVATE AEROLIN_C_COMPILER="${CMAKE_C_COMPILER}")
target_link_libraries(aerolin_cli PUBLIC aerolin_gen aerolin_rt ${CMAKE_DL_LIBS})

add_executable(aerolin main.c)
target_link_libraries(aerolin PRIVATE aerolin_cli)
# The command sits at the top of the build tree (build/aerolin), where the README and scripts call it.
set_target_properties(aerolin PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
