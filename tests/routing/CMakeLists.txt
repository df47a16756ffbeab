# Adaptive routing: the on-board policy (no PE/OA) and the training / problem side.
include(GoogleTest)
add_executable(test_routing_policy test_policy.cpp)
target_link_libraries(test_routing_policy PRIVATE areabench_route nlohmann_json::nlohmann_json GTest::gtest_main)
# The policy loader's private JSON reader (problems/routing/src/json_reader.hpp) is tested directly.
target_include_directories(test_routing_policy PRIVATE ${PROJECT_SOURCE_DIR}/problems/routing/src)
target_compile_definitions(test_routing_policy PRIVATE AREABENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
areabench_warnings(test_routing_policy)
gtest_discover_tests(test_routing_policy DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 60)

add_executable(test_routing_training test_training.cpp)
target_link_libraries(test_routing_training PRIVATE areabench_all nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(test_routing_training PRIVATE AREABENCH_INSTANCES="${PROJECT_SOURCE_DIR}/instances")
areabench_warnings(test_routing_training)
gtest_discover_tests(test_routing_training DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

add_executable(test_routing_streams test_streams.cpp)
target_link_libraries(test_routing_streams PRIVATE areabench_all areabench_runner nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(test_routing_streams PRIVATE AREABENCH_INSTANCES="${PROJECT_SOURCE_DIR}/instances")
areabench_warnings(test_routing_streams)
gtest_discover_tests(test_routing_streams DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
