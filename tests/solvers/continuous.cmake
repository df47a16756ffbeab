# test_solvers_continuous: ga, nlopt, ipopt, ompl solvers and the Ipopt surrogate (issue 3).
# Included from tests/solvers/CMakeLists.txt.
add_executable(test_solvers_continuous ${CMAKE_CURRENT_LIST_DIR}/test_continuous.cpp)
target_link_libraries(test_solvers_continuous PRIVATE areabench_all GTest::gtest_main)
target_compile_definitions(test_solvers_continuous PRIVATE AREABENCH_INSTANCES="${PROJECT_SOURCE_DIR}/instances")
areabench_warnings(test_solvers_continuous)
gtest_discover_tests(test_solvers_continuous DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
