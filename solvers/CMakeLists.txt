# Solvers: one folder each; every .cpp in a solver folder is compiled in. Register a new solver
# with one line in registry.cpp. Heavy headers (OMPL, Boost.Graph, pagmo, Ipopt) stay inside
# their solver's .cpp files.
file(GLOB AREABENCH_SOLVER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/*.cpp)
add_library(areabench_solvers STATIC registry.cpp ${AREABENCH_SOLVER_SOURCES})
target_include_directories(areabench_solvers PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(areabench_solvers PUBLIC areabench_core areabench_problems areabench_objectives)
areabench_warnings(areabench_solvers)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/deps.cmake)
  include(${CMAKE_CURRENT_SOURCE_DIR}/deps.cmake)
endif()

# Everything a front end needs: registries filled with every component.
add_library(areabench_all INTERFACE)
target_link_libraries(areabench_all INTERFACE areabench_registry areabench_solvers areabench_problems
                      areabench_objectives areabench_core)
target_link_libraries(areabench_solvers PUBLIC areabench_registry)  # solvers may build other solvers by name
