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
