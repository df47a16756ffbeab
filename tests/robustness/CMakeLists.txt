# Robustness: bad input of every kind ends with exit 2 and a message naming the file / spec /
# option and what was expected (issue 8). One executable; every test_*.cpp in this folder is part
# of it (add a file, re-run cmake). robust_helpers.* run the CLI without a shell under a time and
# memory watch.
file(GLOB robustness_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(test_robustness ${robustness_sources} robust_helpers.cpp)
target_include_directories(test_robustness PRIVATE ${PROJECT_SOURCE_DIR}/tests/core ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(test_robustness PRIVATE areabench_all areabench_runner SQLite::SQLite3 nlohmann_json::nlohmann_json
                      GTest::gtest_main)
target_compile_definitions(test_robustness PRIVATE
  AREABENCH_INSTANCES="${PROJECT_SOURCE_DIR}/instances"
  AREABENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  AREABENCH_PYTHON="/usr/bin/python3"
  AREABENCH_TEST_WITH_NETCDF=$<BOOL:${AREABENCH_WITH_NETCDF}>
  AREABENCH_CLI="$<TARGET_FILE:areabench>")
add_dependencies(test_robustness areabench)
areabench_warnings(test_robustness)
gtest_discover_tests(test_robustness DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)

# Schema and C++ checks cannot drift: every bundled instance passes instances/instance.schema.json
# (and the schema rejects check_schema.py's own mutations); MutationCorpus.* checks that every
# mutant the C++ side accepts passes the schema too.
file(GLOB _bundled_instances ${PROJECT_SOURCE_DIR}/instances/*.json)
list(FILTER _bundled_instances EXCLUDE REGEX "\\.schema\\.json$")
add_test(NAME schema_bundled_instances
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/core/check_schema.py
                 ${PROJECT_SOURCE_DIR}/instances/instance.schema.json ${_bundled_instances})
set_tests_properties(schema_bundled_instances PROPERTIES TIMEOUT 60)
