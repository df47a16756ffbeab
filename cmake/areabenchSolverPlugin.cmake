# areabench_add_solver_plugin(<name> SOURCES <files> [LIBRARIES <targets>] [OUTPUT_DIRECTORY <dir>]):
# a solver plugin, the MODULE library areabench_solver_<name>.so (target areabench_solver_<name>)
# that registers one or more solvers (core/include/areabench/plugin.hpp, solvers/README.md). The
# areabench command loads it with --plugin FILE, a suite's "plugins", or from AREABENCH_PLUGIN_DIR
# (every areabench_solver_*.so there).
#
# Provided by find_package(areabench) (installed beside areabenchConfig.cmake) and used by the
# areabench build itself for its test plugins. The plugin links areabench::core (static,
# position-independent) and LIBRARIES privately, keeps their symbols to itself (--exclude-libs,
# hidden visibility: it exports areabench_plugin() only, so it never interposes on the command's
# own copies), and --no-undefined makes a missing symbol a link error rather than a dlopen()
# failure. It is compatible with every areabench of the same plugin ABI major version.
function(areabench_add_solver_plugin name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "OUTPUT_DIRECTORY" "SOURCES;LIBRARIES")
  if(NOT arg_SOURCES)
    message(FATAL_ERROR "areabench_add_solver_plugin(${name}): no SOURCES")
  endif()
  if(NOT name MATCHES "^[A-Za-z0-9_]+$")
    message(FATAL_ERROR "areabench_add_solver_plugin(${name}): the name may hold letters, digits and '_' only")
  endif()
  set(target areabench_solver_${name})
  add_library(${target} MODULE ${arg_SOURCES})
  target_link_libraries(${target} PRIVATE areabench::core ${arg_LIBRARIES})
  target_compile_features(${target} PRIVATE cxx_std_20)
  target_link_options(${target} PRIVATE LINKER:--exclude-libs,ALL LINKER:--no-undefined)
  set_target_properties(${target} PROPERTIES PREFIX "" OUTPUT_NAME areabench_solver_${name} SUFFIX ".so"
                                             CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
                                             POSITION_INDEPENDENT_CODE ON)
  if(arg_OUTPUT_DIRECTORY)
    set_target_properties(${target} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${arg_OUTPUT_DIRECTORY})
  endif()
endfunction()
