# areabench_registry: the registries filled with every component and the run protocol (README.md).
# It sits above solvers, problems, objectives and io, whose registration functions it calls, and
# below bench/runner, cli and python, which run solvers only through it.
add_library(areabench_registry STATIC src/registry_access.cpp src/protocol.cpp)
target_include_directories(areabench_registry PUBLIC include)
target_link_libraries(areabench_registry PUBLIC areabench_core areabench_solvers areabench_problems areabench_objectives)
areabench_warnings(areabench_registry)

# Everything a front end needs: registries filled with every component, and the plugins built.
add_library(areabench_all INTERFACE)
target_link_libraries(areabench_all INTERFACE areabench_registry areabench_solvers areabench_problems
                      areabench_objectives areabench_core)
get_property(_solver_plugins GLOBAL PROPERTY AREABENCH_SOLVER_PLUGIN_TARGETS)
if(_solver_plugins)
  add_dependencies(areabench_all ${_solver_plugins})
endif()
