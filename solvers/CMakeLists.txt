# Solvers: one folder each; every .cpp in a solver folder is compiled in. Register a new solver
# with one line in registry.cpp. Heavy headers (Boost.Graph) stay inside their solver's .cpp files.
#
# Headers: a header that another folder uses (another solver, a plugin, cli/, bench/, tests/, a
# project using the installed package) is public and lives in <folder>/include/areabench/solvers/
# <name>.hpp, included as "areabench/solvers/<name>.hpp"; every <folder>/include found here is a
# public include folder of areabench_solvers, installed to <prefix>/include (cmake/Install.cmake),
# so a new solver's public header needs no line here.
# A header only its own folder uses stays beside its .cpp files, included as "<name>.hpp". The
# solvers/ folder itself is no include path: no solver reaches into another by "../".
#
# Plugins: the solvers of a heavy optional dependency (AREABENCH_WITH_*, see the top
# CMakeLists.txt) are split in two. <folder>/<folder>.cpp holds the algorithm, the only file that
# includes the dependency, and goes into the dependency's plugin: a MODULE library
# areabench_plugin_<plugin>.so that the registry dlopen()s when such a solver is first made
# (core/include/areabench/plugin.hpp); solvers/plugins/<plugin>.cpp exports its table.
# <folder>/<folder>_info.cpp (the ParamSet and the SolverInfo) and any other file of the folder
# stay in areabench_solvers, so `list` and every solver without the dependency load none of it.
# With the option OFF the folder is left out and registry.cpp sees AREABENCH_HAVE_<SOLVER>=0.
#   plugin | option | imported target | solver folders
set(_areabench_plugins
  "pagmo|PAGMO|Pagmo::pagmo|ga,ga_mixed"
  "nlopt|NLOPT|${AREABENCH_NLOPT_TARGET}|nlopt,nlopt_gamma"
  "ipopt|IPOPT|PkgConfig::IPOPT|ipopt"
  "ompl|OMPL|areabench::ompl|ompl")
file(GLOB AREABENCH_SOLVER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/*.cpp)
list(FILTER AREABENCH_SOLVER_SOURCES EXCLUDE REGEX "/plugins/[^/]*\\.cpp$")
set(_have)
foreach(_entry ${_areabench_plugins})
  string(REPLACE "|" ";" _fields "${_entry}")
  list(GET _fields 1 _option)
  list(GET _fields 3 _folders)
  string(REPLACE "," ";" _folders "${_folders}")
  foreach(_solver ${_folders})
    string(TOUPPER ${_solver} _upper)
    list(FILTER AREABENCH_SOLVER_SOURCES EXCLUDE REGEX "/${_solver}/${_solver}\\.cpp$")
    if(AREABENCH_WITH_${_option})
      list(APPEND _have AREABENCH_HAVE_${_upper}=1)
    else()
      list(FILTER AREABENCH_SOLVER_SOURCES EXCLUDE REGEX "/${_solver}/[^/]*\\.cpp$")
      list(APPEND _have AREABENCH_HAVE_${_upper}=0)
    endif()
  endforeach()
endforeach()
add_library(areabench_solvers STATIC registry.cpp ${AREABENCH_SOLVER_SOURCES})
# Only registry.cpp needs to know which solvers are built (the other sources keep their flags).
set_source_files_properties(registry.cpp PROPERTIES COMPILE_DEFINITIONS "${_have}")
# A folder left out by its option keeps its public headers (the options struct of a plugin solver
# is part of the plugin interface, tests/plugins uses it either way).
file(GLOB _public_include_dirs LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/include)
target_include_directories(areabench_solvers PUBLIC ${_public_include_dirs})
target_link_libraries(areabench_solvers PUBLIC areabench_core areabench_problems areabench_objectives)
areabench_warnings(areabench_solvers)
include(${CMAKE_CURRENT_SOURCE_DIR}/deps.cmake)

# One plugin per dependency (cmake/Plugins.cmake); it links areabench_solvers for the helpers
# its algorithms use (baselines, continuous paths, look-back, the surrogate).
foreach(_entry ${_areabench_plugins})
  string(REPLACE "|" ";" _fields "${_entry}")
  list(GET _fields 0 _plugin)
  list(GET _fields 1 _option)
  list(GET _fields 2 _dependency)
  list(GET _fields 3 _folders)
  if(NOT AREABENCH_WITH_${_option})
    continue()
  endif()
  string(REPLACE "," ";" _folders "${_folders}")
  set(_sources plugins/${_plugin}.cpp)
  foreach(_solver ${_folders})
    list(APPEND _sources ${_solver}/${_solver}.cpp)
  endforeach()
  areabench_add_plugin(${_plugin} SOURCES ${_sources}
                       LIBRARIES areabench_solvers ${_dependency} Boost::headers Threads::Threads)
  # protocol/CMakeLists.txt makes areabench_all (every front end) depend on these.
  set_property(GLOBAL APPEND PROPERTY AREABENCH_SOLVER_PLUGIN_TARGETS areabench_plugin_${_plugin})
endforeach()
