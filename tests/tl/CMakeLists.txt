# test_tl: instance -> PE adapter, A = dTLr/dc (tangent vs finite differences), linear and
# Monte-Carlo TL objectives, TL re-linearised at another background, the linear_tl_path problem,
# the tl CLI.
add_executable(test_tl
  test_jacobian.cpp
  test_objectives.cpp
  test_thesis.cpp
  test_cli_tl.cpp
  test_relin_tl.cpp
  test_gram.cpp
)
target_link_libraries(test_tl PRIVATE areabench_all areabench_tl areabench_runner nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(test_tl PRIVATE
  AREABENCH_INSTANCES="${PROJECT_SOURCE_DIR}/instances"
  AREABENCH_RAM_STANDARD="${PROJECT_SOURCE_DIR}/tests/pe/data"
  AREABENCH_CLI="$<TARGET_FILE:areabench>")
add_dependencies(test_tl areabench)
target_include_directories(test_tl PRIVATE ${PROJECT_SOURCE_DIR}/tests/core)  # helpers.hpp
target_include_directories(test_tl PRIVATE ${PROJECT_SOURCE_DIR}/bench/common/include)  # long_section.hpp
areabench_warnings(test_tl)
gtest_discover_tests(test_tl DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
