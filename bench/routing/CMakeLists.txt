# bench_route: the on-board policy (issue 10 targets: decision <= 10 us, load <= 5 ms); links only
# areabench_route (no PE, no OA).
add_executable(bench_route bench_route.cpp)
target_link_libraries(bench_route PRIVATE areabench_route benchmark::benchmark)
areabench_warnings(bench_route)

# bench_routing_train: the offline training on mb06-b5 (target <= 5 min on 2 cores for 6 candidates,
# 100 truths, 20 realizations) and on thermocline-regimes.
add_executable(bench_routing_train bench_routing_train.cpp)
target_link_libraries(bench_routing_train PRIVATE areabench_all benchmark::benchmark)
target_compile_definitions(bench_routing_train PRIVATE AREABENCH_INSTANCES="${PROJECT_SOURCE_DIR}/instances")
areabench_warnings(bench_routing_train)

# routing_compare (issue 26): every routing rule on one problem object (shared test simulation),
# paired differences to the base path and the best static candidate; a plain executable.
add_executable(routing_compare routing_compare.cpp)
target_link_libraries(routing_compare PRIVATE areabench_all nlohmann_json::nlohmann_json)
areabench_warnings(routing_compare)
