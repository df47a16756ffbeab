# bench_yoyo: the yoyo_params grid (linear 4 x 4 with 100 truths; the vehicle simulator) as Google
# Benchmarks; `bench_yoyo --study [--mc]` prints the thesis Ch. 9.4 comparison (linear, svp and MC
# grids plus gamma = inf, optima, paired differences, Spearman rank agreement with its bootstrap SE)
# on mb06-b5 and mb06-b5-lr400; `--physics` the band decomposition (objectives/yoyo/README.md).
add_executable(bench_yoyo bench_yoyo.cpp)
target_link_libraries(bench_yoyo PRIVATE areabench_all areabench_yoyo benchmark::benchmark nlohmann_json::nlohmann_json)
target_compile_definitions(bench_yoyo PRIVATE AREABENCH_INSTANCES="${PROJECT_SOURCE_DIR}/instances")
areabench_warnings(bench_yoyo)
