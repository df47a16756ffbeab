# Solver conformance suite (every registered solver x every compatible small instance x every
# applicable path problem) and the thesis-figure checks on the MB06-like instances.
include(GoogleTest)
add_executable(test_solvers_conformance test_conformance.cpp test_lookback_kernel.cpp test_bnb.cpp test_budgets.cpp)
target_link_libraries(test_solvers_conformance PRIVATE areabench_all areabench_bench_common GTest::gtest_main)
target_compile_definitions(test_solvers_conformance PRIVATE AREABENCH_INSTANCES="${PROJECT_SOURCE_DIR}/instances")
areabench_warnings(test_solvers_conformance)
gtest_discover_tests(test_solvers_conformance DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

add_executable(test_thesis_figures test_thesis_figures.cpp)
target_link_libraries(test_thesis_figures PRIVATE areabench_all GTest::gtest_main)
target_compile_definitions(test_thesis_figures PRIVATE AREABENCH_INSTANCES="${PROJECT_SOURCE_DIR}/instances")
areabench_warnings(test_thesis_figures)
gtest_discover_tests(test_thesis_figures DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
include(${CMAKE_CURRENT_SOURCE_DIR}/continuous.cmake OPTIONAL)
