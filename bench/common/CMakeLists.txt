# Helpers shared by the Google Benchmark binaries (header only): thread CPU time, the log-log
# least-squares slope and the counters of the scaling curves (bench/README.md "Scaling curves").
add_library(areabench_bench_common INTERFACE)
target_include_directories(areabench_bench_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(areabench_bench_common INTERFACE benchmark::benchmark)
