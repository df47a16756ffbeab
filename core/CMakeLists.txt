# areabench_core: instances, path graph, problem / solver / objective interfaces, registries.
add_library(areabench_core STATIC
  src/grid.cpp src/bigcount.cpp src/json_reader.cpp src/instance.cpp src/graph.cpp
  src/params.cpp src/solver.cpp src/registry.cpp)
target_include_directories(areabench_core PUBLIC include)
target_link_libraries(areabench_core PUBLIC Eigen3::Eigen PRIVATE nlohmann_json::nlohmann_json)
areabench_warnings(areabench_core)

# The registry accessors call every component's registration function; link this last.
add_library(areabench_registry STATIC src/registry_access.cpp src/protocol.cpp)
target_link_libraries(areabench_registry PUBLIC areabench_core areabench_solvers areabench_problems areabench_objectives)
areabench_warnings(areabench_registry)
