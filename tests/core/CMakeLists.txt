add_executable(test_core test_graph.cpp test_oa.cpp test_solvers_basic.cpp test_instance.cpp test_cli.cpp test_stats_lru.cpp
  test_distribute.cpp test_banded_oa.cpp)
target_link_libraries(test_core PRIVATE areabench_all areabench_runner nlohmann_json::nlohmann_json GTest::gtest_main)
# bench/common headers used by tests (header-only, no Google Benchmark): long_section.hpp.
target_include_directories(test_core PRIVATE ${PROJECT_SOURCE_DIR}/bench/common/include)
target_compile_definitions(test_core PRIVATE
  AREABENCH_INSTANCES="${PROJECT_SOURCE_DIR}/instances"
  AREABENCH_CLI="$<TARGET_FILE:areabench>")
add_dependencies(test_core areabench)
areabench_warnings(test_core)
gtest_discover_tests(test_core DISCOVERY_TIMEOUT 60)
