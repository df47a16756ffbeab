# bench_bnb: branch and bound with the window bound (issue 13 target: mb06-b5's optimum proven, or
# a proven gap < 0.5 %, within 10 min on 2 cores), its tables, and bnb against exhaustive search.
add_executable(bench_bnb bench_bnb.cpp)
target_link_libraries(bench_bnb PRIVATE areabench_all areabench_bench_common benchmark::benchmark)
target_compile_definitions(bench_bnb PRIVATE AREABENCH_INSTANCES="${PROJECT_SOURCE_DIR}/instances")
areabench_warnings(bench_bnb)
