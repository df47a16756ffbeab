# test_runner: suites, sweeps (isolation, resume after SIGKILL, MPI), database, compare, report, generator.
add_executable(test_runner test_suite.cpp test_sweep.cpp test_compare.cpp test_report.cpp test_report_scaling.cpp test_export.cpp test_helpers.cpp
  test_param_study.cpp
  test_statistics.cpp test_mpi_study.cpp test_report_routing.cpp)
target_link_libraries(test_runner PRIVATE areabench_runner SQLite::SQLite3 nlohmann_json::nlohmann_json GTest::gtest_main)
# report_stats.hpp, report_scaling.hpp: private headers of the runner (bench/runner/src), tested
# directly; tests/core/scratch.hpp: temporary folders and command capture shared by the test folders.
target_include_directories(test_runner PRIVATE ${PROJECT_SOURCE_DIR}/bench/runner/src ${PROJECT_SOURCE_DIR}/tests/core)
target_compile_definitions(test_runner PRIVATE
  AREABENCH_CLI="$<TARGET_FILE:areabench>"
  AREABENCH_SOURCE_DIR="${AREABENCH_SOURCE_DIR}"
  AREABENCH_TEST_WITH_MPI=$<BOOL:${AREABENCH_WITH_MPI}>)
add_dependencies(test_runner areabench)
areabench_warnings(test_runner)
include(GoogleTest)
gtest_discover_tests(test_runner DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
# Resume by status: env-error runs retried, error rows with --retry-errors (a shell test on the command).
add_test(NAME runner.env_error_resume
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/env_error_resume.sh $<TARGET_FILE:areabench> ${AREABENCH_PLUGIN_BUILD_DIR}
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(runner.env_error_resume PROPERTIES TIMEOUT 120)
