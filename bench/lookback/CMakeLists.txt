# bench_lookback: n-step look-back speed on the MB06-like instance (issue 3 targets: 1-step <= 0.5 s,
# 2-step <= 2 s, 3-step <= 10 s wall on 2 cores), growth with n and the level count, and the
# exhaustive-search throughput on small.json.
add_executable(bench_lookback bench_lookback.cpp)
target_link_libraries(bench_lookback PRIVATE areabench_all areabench_bench_common benchmark::benchmark)
target_compile_definitions(bench_lookback PRIVATE AREABENCH_INSTANCES="${PROJECT_SOURCE_DIR}/instances")
areabench_warnings(bench_lookback)
