# Plugins (core/include/areabench/plugin.hpp): what loads them and when, the search path, the
# versioned ABI (what loads, what is refused and how), solver plugins that register solvers
# (--plugin, AREABENCH_PLUGIN_DIR, name clashes), and files that are not complete libraries.
#
# Test plugins (variant_plugin.cpp, one library per variant, all in build/tests/plugins/<folder>):
#   ok/areabench_solver_test.so         registers test_descend, built against this build's headers;
#   comment_edit/areabench_solver_test.so  the same, built against a copy of the headers with
#       comments edited and a new non-virtual function: an "old" plugin that must still load;
#   layout_edit/areabench_solver_test.so   built against headers where SolveOptions gained a
#       member and nobody bumped the ABI: refused by the layout check, naming the figure;
#   major/areabench_solver_test.so      stamped with the next major version: refused, naming both;
#   minor/areabench_solver_test.so      stamped with a newer minor: refused (older ones load);
#   clash/areabench_solver_test.so      registers "lookback": refused (a built-in's name);
#   bad_abi/areabench_plugin_pagmo.so   an internal plugin of the next major.
set(_plugins_dir ${CMAKE_CURRENT_BINARY_DIR})
set(_comment_edits
  "areabench/solver.hpp|// Solver interface (Ceres-style Options / Summary value types).|// Solver interface (Ceres-style Options / Summary value types).\\n// A comment added after the plugin was built."
  "areabench/solver.hpp|class Solver {|// A function added after the plugin was built.\\ninline int plugin_test_new_function() { return 42@SEMI@ }\\n\\nclass Solver {"
  "areabench/registry.hpp|// Name -> factory registries|// (edited comment) Name -> factory registries")
set(_layout_edits "areabench/solver.hpp|struct SolveOptions {|struct SolveOptions {\\n  int added = 0@SEMI@")
file(GLOB _core_headers CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/core/include/areabench/*.hpp)
foreach(kind comment layout)
  string(JOIN "@@" _edits ${_${kind}_edits})
  add_custom_command(OUTPUT ${_plugins_dir}/headers_${kind}/stamp
    COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -DCOPY=${_plugins_dir}/headers_${kind}/include
            "-DEDITS=${_edits}" -DSTAMP=${_plugins_dir}/headers_${kind}/stamp
            -P ${CMAKE_CURRENT_SOURCE_DIR}/edit_headers.cmake
    DEPENDS ${_core_headers} ${CMAKE_CURRENT_SOURCE_DIR}/edit_headers.cmake
    COMMENT "tests/plugins: core headers with the ${kind} edit" VERBATIM)
  add_custom_target(test_plugin_headers_${kind} DEPENDS ${_plugins_dir}/headers_${kind}/stamp)
endforeach()

set(_variants)
function(test_plugin folder)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "HEADERS;NAME" "DEFINES")
  set(t test_plugin_${folder})
  add_library(${t} MODULE variant_plugin.cpp)
  target_link_libraries(${t} PRIVATE areabench_core)
  target_compile_definitions(${t} PRIVATE ${arg_DEFINES})
  if(arg_HEADERS)
    target_include_directories(${t} BEFORE PRIVATE ${_plugins_dir}/headers_${arg_HEADERS}/include)
    add_dependencies(${t} test_plugin_headers_${arg_HEADERS})
  endif()
  if(NOT arg_NAME)
    set(arg_NAME areabench_solver_test)
  endif()
  target_link_options(${t} PRIVATE LINKER:--exclude-libs,ALL LINKER:--no-undefined)
  set_target_properties(${t} PROPERTIES PREFIX "" OUTPUT_NAME ${arg_NAME} LIBRARY_OUTPUT_DIRECTORY ${_plugins_dir}/${folder}
                                      CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  areabench_warnings(${t})
  set(_variants ${_variants} ${t} PARENT_SCOPE)
endfunction()
test_plugin(ok)
test_plugin(comment_edit HEADERS comment)
test_plugin(layout_edit HEADERS layout)
test_plugin(major DEFINES VARIANT_MAJOR_DELTA=1)
test_plugin(minor DEFINES VARIANT_MINOR_DELTA=1)
test_plugin(clash DEFINES VARIANT_NAME="lookback")
test_plugin(bad_abi DEFINES VARIANT_MAJOR_DELTA=1 VARIANT_INTERNAL NAME areabench_plugin_pagmo)
# The SDK's own example (examples/cpp_plugin), built in tree by the same function the installed
# package exports; tests/package builds it again against the installed package.
areabench_add_solver_plugin(random_path SOURCES ${PROJECT_SOURCE_DIR}/examples/cpp_plugin/random_path.cpp
                            OUTPUT_DIRECTORY ${_plugins_dir}/example)

add_executable(test_plugins test_plugins.cpp ${PROJECT_SOURCE_DIR}/examples/in_tree/hill_climb.cpp)
target_link_libraries(test_plugins PRIVATE areabench_all GTest::gtest_main)
target_include_directories(test_plugins PRIVATE ${PROJECT_SOURCE_DIR}/tests/core)
target_compile_definitions(test_plugins PRIVATE
  AREABENCH_INSTANCES="${PROJECT_SOURCE_DIR}/instances"
  AREABENCH_CLI="$<TARGET_FILE:areabench>"
  AREABENCH_TEST_PLUGINS="${_plugins_dir}"
  AREABENCH_BAD_ABI_DIR="${_plugins_dir}/bad_abi"
  AREABENCH_TEST_SCRATCH="${CMAKE_CURRENT_BINARY_DIR}/scratch"
  AREABENCH_TEST_WITH_PAGMO=$<BOOL:${AREABENCH_WITH_PAGMO}>
  AREABENCH_TEST_WITH_NETCDF=$<BOOL:${AREABENCH_WITH_NETCDF}>
  AREABENCH_TEST_PLUGIN_DIR="${AREABENCH_PLUGIN_BUILD_DIR}")
add_dependencies(test_plugins areabench ${_variants} areabench_solver_random_path)
areabench_warnings(test_plugins)
gtest_discover_tests(test_plugins DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)

# The guard of the version rule: core/src/plugin_abi_guard.cpp compiles against this build's
# headers and against the comment-edited copy, and fails (asking for a major bump) against the
# copy where SolveOptions gained a member (abi_guard.cmake).
add_test(NAME plugins.abi_guard
         COMMAND ${CMAKE_COMMAND} -DCXX=${CMAKE_CXX_COMPILER} -DSOURCE=${PROJECT_SOURCE_DIR}/core/src/plugin_abi_guard.cpp
                 -DCORE_INCLUDE=${PROJECT_SOURCE_DIR}/core/include -DGENERATED_INCLUDE=${PROJECT_BINARY_DIR}/core/include
                 "-DSYSTEM_INCLUDES=$<JOIN:$<TARGET_PROPERTY:Eigen3::Eigen,INTERFACE_INCLUDE_DIRECTORIES>,@@>"
                 -DEDITED=${_plugins_dir}/headers_comment/include -DLAYOUT=${_plugins_dir}/headers_layout/include
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/abi_guard.cmake)
set_tests_properties(plugins.abi_guard PROPERTIES TIMEOUT 120)
# solvers/README.md shows the examples verbatim (readme_examples.cmake).
add_test(NAME plugins.readme_examples COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/readme_examples.cmake)
