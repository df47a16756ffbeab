# bench_fleet: coordinate descent with 1-step look-back on K mb06-b5-sized sections vs one
# single-section 1-step look-back in the same run (issue 24), and the memory of one fleet
# evaluation against K.
add_executable(bench_fleet bench_fleet.cpp)
target_link_libraries(bench_fleet PRIVATE areabench_all benchmark::benchmark nlohmann_json::nlohmann_json)
target_compile_definitions(bench_fleet PRIVATE AREABENCH_INSTANCES="${PROJECT_SOURCE_DIR}/instances")
areabench_warnings(bench_fleet)
