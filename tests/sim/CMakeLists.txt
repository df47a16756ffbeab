# test_sim: truths (covariance, interpolation, CRN), tracks (a graph path scores as the path),
# per-truth MC TL, the vehicle simulator and the adaptive yoyo controller.
add_executable(test_sim
  test_truth.cpp
  test_track.cpp
  test_vehicle.cpp
)
target_link_libraries(test_sim PRIVATE areabench_sim areabench_core GTest::gtest_main)
target_compile_definitions(test_sim PRIVATE AREABENCH_INSTANCES="${PROJECT_SOURCE_DIR}/instances")
target_include_directories(test_sim PRIVATE ${PROJECT_SOURCE_DIR}/tests/core)  # helpers.hpp
areabench_warnings(test_sim)
gtest_discover_tests(test_sim DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
