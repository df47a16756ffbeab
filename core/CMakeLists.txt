# areabench_core: instances, path graph, problem / solver / objective interfaces, registries.
add_library(areabench_core STATIC
  src/grid.cpp src/bigcount.cpp src/json_reader.cpp src/instance.cpp src/graph.cpp
  src/params.cpp src/solver.cpp src/registry.cpp src/format.cpp)
target_include_directories(areabench_core PUBLIC include ${CMAKE_CURRENT_BINARY_DIR}/include)
target_link_libraries(areabench_core PUBLIC Eigen3::Eigen PRIVATE nlohmann_json::nlohmann_json fmt::fmt)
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

# The registry accessors call every component's registration function; link this last.
add_library(areabench_registry STATIC src/registry_access.cpp)
target_link_libraries(areabench_registry PUBLIC areabench_core areabench_solvers areabench_problems areabench_objectives)
areabench_warnings(areabench_registry)
