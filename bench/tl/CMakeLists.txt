# bench_tl: A by tangent-linear vs central differences, PE solve, MC throughput, linear_tl
# evaluation; `bench_tl --tl_study` prints the thesis Ch. 5.4.2 / Fig. 5-8c / 5-9e study.
add_executable(bench_tl bench_tl.cpp)
target_link_libraries(bench_tl PRIVATE areabench_all areabench_tl areabench_bench_allocations benchmark::benchmark)
target_compile_definitions(bench_tl PRIVATE AREABENCH_INSTANCES="${PROJECT_SOURCE_DIR}/instances")
areabench_warnings(bench_tl)
