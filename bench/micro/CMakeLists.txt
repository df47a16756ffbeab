# Micro-benchmarks of the OA kernels and exhaustive search (Google Benchmark).
add_executable(bench_oa bench_oa.cpp)
target_link_libraries(bench_oa PRIVATE areabench_all areabench_bench_common areabench_bench_allocations benchmark::benchmark)
target_compile_definitions(bench_oa PRIVATE AREABENCH_INSTANCES="${PROJECT_SOURCE_DIR}/instances")
areabench_warnings(bench_oa)
