# bench_route: the on-board policy (issue 10 targets: decision <= 10 us, load <= 5 ms); links only
# areabench_route (no PE, no OA).
add_executable(bench_route bench_route.cpp)
target_link_libraries(bench_route PRIVATE areabench_route benchmark::benchmark)
areabench_warnings(bench_route)
