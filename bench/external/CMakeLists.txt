# The ask-tell pipe's overhead per evaluation against a direct AskTellTask::evaluate in the same
# run (Google Benchmark), with a minimal C++ client (pipe_client) and a plain Python one.
add_executable(pipe_client pipe_client.cpp)
target_link_libraries(pipe_client PRIVATE nlohmann_json::nlohmann_json)
areabench_warnings(pipe_client)
add_executable(bench_external bench_external.cpp)
target_link_libraries(bench_external PRIVATE areabench_runner benchmark::benchmark)
target_compile_definitions(bench_external PRIVATE
  AREABENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  AREABENCH_PIPE_CLIENT="$<TARGET_FILE:pipe_client>")
add_dependencies(bench_external pipe_client)
areabench_warnings(bench_external)
