# Solver plugins (core/include/areabench/plugin.hpp): what loads them and when, the search path,
# and the refusals of a missing or incompatible plugin, in process and through the command.
# bad_abi/areabench_plugin_pagmo.so is a plugin of another ABI for the refusal tests: a table
# compiled as if make_ga's signature had changed and nobody had bumped anything. Its
# areabench/plugin_abi.hpp comes from cmake/PluginAbi.cmake run on a copy of the public headers
# with that one edit (abi_headers.cmake), found before the build's own.
set(_edited ${CMAKE_CURRENT_BINARY_DIR}/edited_abi)
areabench_plugin_abi_headers(${PROJECT_SOURCE_DIR} _abi_headers)
add_custom_command(OUTPUT ${_edited}/include/areabench/plugin_abi.hpp
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -DCOPY=${_edited}/tree
          -DOUT=${_edited}/include/areabench/plugin_abi.hpp -DEDIT_FILE=solvers/ga/include/areabench/solvers/ga.hpp
          "-DEDIT_FROM=make_ga(const GaOptions& o)" "-DEDIT_TO=make_ga(GaOptions o)"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/abi_headers.cmake
  DEPENDS ${_abi_headers} ${PROJECT_SOURCE_DIR}/cmake/PluginAbi.cmake ${CMAKE_CURRENT_SOURCE_DIR}/abi_headers.cmake
  COMMENT "test_plugin_bad_abi: plugin ABI fingerprint of edited headers" VERBATIM)
add_library(test_plugin_bad_abi MODULE bad_abi_plugin.cpp ${_edited}/include/areabench/plugin_abi.hpp)
target_include_directories(test_plugin_bad_abi BEFORE PRIVATE ${_edited}/include)
target_link_libraries(test_plugin_bad_abi PRIVATE areabench_core)
set_target_properties(test_plugin_bad_abi PROPERTIES PREFIX "" OUTPUT_NAME areabench_plugin_pagmo
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/bad_abi)

add_executable(test_plugins test_plugins.cpp)
target_link_libraries(test_plugins PRIVATE areabench_all GTest::gtest_main)
target_include_directories(test_plugins PRIVATE ${PROJECT_SOURCE_DIR}/tests/core)
target_compile_definitions(test_plugins PRIVATE
  AREABENCH_INSTANCES="${PROJECT_SOURCE_DIR}/instances"
  AREABENCH_CLI="$<TARGET_FILE:areabench>"
  AREABENCH_BAD_ABI_DIR="${CMAKE_CURRENT_BINARY_DIR}/bad_abi"
  AREABENCH_TEST_SCRATCH="${CMAKE_CURRENT_BINARY_DIR}/scratch"
  AREABENCH_TEST_WITH_PAGMO=$<BOOL:${AREABENCH_WITH_PAGMO}>
  AREABENCH_TEST_PLUGIN_DIR="${AREABENCH_PLUGIN_BUILD_DIR}")
add_dependencies(test_plugins areabench test_plugin_bad_abi)
areabench_warnings(test_plugins)
gtest_discover_tests(test_plugins DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)

# The fingerprint follows the headers: an untouched copy gives the build's value, each edited
# plugin-facing signature another one (abi_fingerprint.cmake).
add_test(NAME plugins.abi_fingerprint
         COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/abi_fingerprint
                 -DBUILT=${PROJECT_BINARY_DIR}/core/include/areabench/plugin_abi.hpp
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/abi_fingerprint.cmake)
