# Helpers shared by the Google Benchmark binaries: thread CPU time, the log-log least-squares slope
# and the counters of the scaling curves (bench/README.md "Scaling curves"), the shelf PE case
# (header only); the process-wide heap-allocation counter (an object library: its malloc must be
# linked into the benchmark executable itself to interpose glibc's).
add_library(areabench_bench_common INTERFACE)
target_include_directories(areabench_bench_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(areabench_bench_common INTERFACE benchmark::benchmark)

add_library(areabench_bench_allocations OBJECT src/count_allocations.cpp)
target_include_directories(areabench_bench_allocations PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
