# areabench_core: instances, path graph, problem / solver / objective interfaces, registries.
add_library(areabench_core STATIC
  src/grid.cpp src/bigcount.cpp src/json_reader.cpp src/instance.cpp src/fleet.cpp src/graph.cpp
  src/params.cpp src/solver.cpp src/solution.cpp src/limits.cpp src/registry.cpp src/format.cpp src/plugin.cpp src/status_line.cpp src/fileio.cpp
  src/distribute.cpp src/plugin_abi_guard.cpp)
target_include_directories(areabench_core PUBLIC include ${CMAKE_CURRENT_BINARY_DIR}/include)
target_link_libraries(areabench_core PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json PRIVATE fmt::fmt Threads::Threads ${CMAKE_DL_LIBS})
# Where the plugin loader looks (core/include/areabench/plugin.hpp): relative to the command
# once installed, this build tree, the configured install prefix.
set(_areabench_plugin_full ${CMAKE_INSTALL_PREFIX}/${AREABENCH_PLUGIN_INSTALL_DIR})
file(RELATIVE_PATH _areabench_plugin_rel ${CMAKE_INSTALL_FULL_BINDIR} ${_areabench_plugin_full})
# ... and relative to the installed Python package (python/), for the module's own .so.
file(RELATIVE_PATH _areabench_module_plugin_rel ${CMAKE_INSTALL_PREFIX}/${AREABENCH_PYTHON_INSTALL_DIR}/areabench
     ${_areabench_plugin_full})
set_source_files_properties(src/plugin.cpp PROPERTIES COMPILE_DEFINITIONS
  "AREABENCH_PLUGIN_REL_DIR=\"${_areabench_plugin_rel}\";AREABENCH_MODULE_PLUGIN_REL_DIR=\"${_areabench_module_plugin_rel}\";AREABENCH_BUILD_DIR=\"${PROJECT_BINARY_DIR}\";AREABENCH_BUILD_PLUGIN_DIR=\"${AREABENCH_PLUGIN_BUILD_DIR}\";AREABENCH_INSTALL_PLUGIN_DIR=\"${_areabench_plugin_full}\"")
areabench_warnings(areabench_core)
# areabench/version.hpp: the version from project(); build_info.cpp: the commit being built,
# regenerated on every build by cmake/BuildInfo.cmake (rewritten only when it changes).
set(AREABENCH_BUILD_TYPE_TEXT "${CMAKE_BUILD_TYPE}")
configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/include/areabench/version.hpp @ONLY)
add_custom_target(areabench_build_info
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/build_info.cpp
          -P ${PROJECT_SOURCE_DIR}/cmake/BuildInfo.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/build_info.cpp
  COMMENT "areabench: recording the commit being built" VERBATIM)
target_sources(areabench_core PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/build_info.cpp)
add_dependencies(areabench_core areabench_build_info)
