# bench_sim: vehicle simulator throughput, truth draws, per-truth OA posterior of a track with and
# without reuse of the DataSet-keyed caches (objectives/sim/README.md has the numbers).
add_executable(bench_sim bench_sim.cpp)
target_link_libraries(bench_sim PRIVATE areabench_sim benchmark::benchmark)
target_compile_definitions(bench_sim PRIVATE AREABENCH_INSTANCES="${PROJECT_SOURCE_DIR}/instances")
areabench_warnings(bench_sim)
