# The `areabench` command line. Subcommands: one cmd_*.cpp each, listed in commands.cpp.
file(GLOB AREABENCH_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(areabench ${AREABENCH_CLI_SOURCES})
target_link_libraries(areabench PRIVATE areabench_all areabench_runner areabench_pe_ramio nlohmann_json::nlohmann_json
                      CLI11::CLI11 fmt::fmt)
areabench_warnings(areabench)
