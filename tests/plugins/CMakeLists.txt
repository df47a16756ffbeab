# Solver plugins (core/include/areabench/plugin.hpp): what loads them and when, the search path,
# and the refusals of a missing or incompatible plugin, in process and through the command.
# bad_abi/areabench_plugin_pagmo.so is a plugin of another ABI for the refusal tests.
add_library(test_plugin_bad_abi MODULE bad_abi_plugin.cpp)
target_link_libraries(test_plugin_bad_abi PRIVATE areabench_core)
set_target_properties(test_plugin_bad_abi PROPERTIES PREFIX "" OUTPUT_NAME areabench_plugin_pagmo
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/bad_abi)

add_executable(test_plugins test_plugins.cpp)
target_link_libraries(test_plugins PRIVATE areabench_all GTest::gtest_main)
target_compile_definitions(test_plugins PRIVATE
  AREABENCH_INSTANCES="${PROJECT_SOURCE_DIR}/instances"
  AREABENCH_CLI="$<TARGET_FILE:areabench>"
  AREABENCH_BAD_ABI_DIR="${CMAKE_CURRENT_BINARY_DIR}/bad_abi"
  AREABENCH_TEST_SCRATCH="${CMAKE_CURRENT_BINARY_DIR}/scratch"
  AREABENCH_TEST_WITH_PAGMO=$<BOOL:${AREABENCH_WITH_PAGMO}>)
add_dependencies(test_plugins areabench test_plugin_bad_abi)
areabench_warnings(test_plugins)
gtest_discover_tests(test_plugins DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
