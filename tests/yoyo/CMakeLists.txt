# test_yoyo: the instance's yoyo block, the yoyo_params problem (evaluators, common random
# numbers, the controller's turns, gamma = inf), its solvers, the CLI. Each test well under 10 s.
add_executable(test_yoyo test_yoyo_instance.cpp test_yoyo_problem.cpp test_yoyo_cli.cpp test_yoyo_memo.cpp test_yoyo_streams.cpp)
target_link_libraries(test_yoyo PRIVATE areabench_all areabench_runner areabench_yoyo nlohmann_json::nlohmann_json GTest::gtest_main)
target_include_directories(test_yoyo PRIVATE ${PROJECT_SOURCE_DIR}/tests/core)
target_compile_definitions(test_yoyo PRIVATE
  AREABENCH_INSTANCES="${PROJECT_SOURCE_DIR}/instances"
  AREABENCH_CLI="$<TARGET_FILE:areabench>")
add_dependencies(test_yoyo areabench)
areabench_warnings(test_yoyo)
gtest_discover_tests(test_yoyo DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
