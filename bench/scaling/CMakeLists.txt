# bench_scaling: scaling curves with fitted and expected exponents (issue 13): OA evaluation vs
# data nodes, SVP points and section length; look-back over long sections; PE vs range steps and
# depth points; yoyo_params linear / MC vs truths and realizations. bench/README.md.
add_executable(bench_scaling bench_scaling.cpp)
target_link_libraries(bench_scaling PRIVATE areabench_all areabench_bench_common benchmark::benchmark)
target_compile_definitions(bench_scaling PRIVATE AREABENCH_INSTANCES="${PROJECT_SOURCE_DIR}/instances")
areabench_warnings(bench_scaling)
