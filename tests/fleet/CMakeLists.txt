# Fleet problem (issue 24): 3-D prior, fleet_svp, the fleet solvers, fleet-file validation.
include(GoogleTest)
add_executable(test_fleet test_fleet.cpp)
target_link_libraries(test_fleet PRIVATE areabench_all nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(test_fleet PRIVATE
  AREABENCH_INSTANCES="${PROJECT_SOURCE_DIR}/instances"
  AREABENCH_CLI="$<TARGET_FILE:areabench>")
add_dependencies(test_fleet areabench)
areabench_warnings(test_fleet)
gtest_discover_tests(test_fleet DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
