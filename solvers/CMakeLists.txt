# Solvers: one folder each; every .cpp in a solver folder is compiled in. Register a new solver
# with one line in registry.cpp. Heavy headers (OMPL, Boost.Graph, pagmo, Ipopt) stay inside
# their solver's .cpp files. The solvers of an optional dependency (AREABENCH_WITH_*, see the top
# CMakeLists.txt) are left out with it; registry.cpp sees AREABENCH_HAVE_<SOLVER>.
set(_areabench_optional_solvers ga:PAGMO nlopt:NLOPT ipopt:IPOPT ompl:OMPL)
file(GLOB AREABENCH_SOLVER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/*.cpp)
set(_have)
foreach(_entry ${_areabench_optional_solvers})
  string(REPLACE ":" ";" _pair ${_entry})
  list(GET _pair 0 _solver)
  list(GET _pair 1 _option)
  string(TOUPPER ${_solver} _upper)
  if(AREABENCH_WITH_${_option})
    list(APPEND _have AREABENCH_HAVE_${_upper}=1)
  else()
    list(FILTER AREABENCH_SOLVER_SOURCES EXCLUDE REGEX "/${_solver}/[^/]*\\.cpp$")
    list(APPEND _have AREABENCH_HAVE_${_upper}=0)
  endif()
endforeach()
add_library(areabench_solvers STATIC registry.cpp ${AREABENCH_SOLVER_SOURCES})
# Only registry.cpp needs to know which solvers are built (the other sources keep their flags).
set_source_files_properties(registry.cpp PROPERTIES COMPILE_DEFINITIONS "${_have}")
target_include_directories(areabench_solvers PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(areabench_solvers PUBLIC areabench_core areabench_problems areabench_objectives)
areabench_warnings(areabench_solvers)
include(${CMAKE_CURRENT_SOURCE_DIR}/deps.cmake)

# Everything a front end needs: registries filled with every component.
add_library(areabench_all INTERFACE)
target_link_libraries(areabench_all INTERFACE areabench_registry areabench_solvers areabench_problems
                      areabench_objectives areabench_core)
