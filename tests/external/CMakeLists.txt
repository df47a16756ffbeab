# test_external: the ask-tell session (AskTellTask, ResultsRecorder, suite tasks) and the
# external-solver pipe (docs/protocol/README.md): every failure mode of a process, and an
# external solver from a suite beside built-in ones in compare. The test solvers are plain
# Python scripts run by Debian's /usr/bin/python3 (solvers/misbehave.py, examples/pipe).
add_executable(test_external test_ask_tell.cpp test_pipe.cpp)
target_link_libraries(test_external PRIVATE areabench_runner SQLite::SQLite3 nlohmann_json::nlohmann_json GTest::gtest_main)
target_include_directories(test_external PRIVATE ${PROJECT_SOURCE_DIR}/tests/core)
target_compile_definitions(test_external PRIVATE
  AREABENCH_CLI="$<TARGET_FILE:areabench>"
  AREABENCH_SOURCE_DIR="${AREABENCH_SOURCE_DIR}")
add_dependencies(test_external areabench)
areabench_warnings(test_external)
include(GoogleTest)
gtest_discover_tests(test_external DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
