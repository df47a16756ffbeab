# Robustness: bad input of every kind ends with exit 2 and a message naming the file / spec /
# option and what was expected (issue 8). One executable; every test_*.cpp in this folder is part
# of it (add a file, re-run cmake).
file(GLOB robustness_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(test_robustness ${robustness_sources})
target_include_directories(test_robustness PRIVATE ${PROJECT_SOURCE_DIR}/tests/core)
target_link_libraries(test_robustness PRIVATE areabench_all nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(test_robustness PRIVATE
  AREABENCH_INSTANCES="${PROJECT_SOURCE_DIR}/instances"
  AREABENCH_CLI="$<TARGET_FILE:areabench>")
add_dependencies(test_robustness areabench)
areabench_warnings(test_robustness)
gtest_discover_tests(test_robustness DISCOVERY_TIMEOUT 60)
