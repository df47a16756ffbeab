# areabench_add_plugin(<name> SOURCES <files> LIBRARIES <targets>): the MODULE library
# areabench_plugin_<name>.so (core/include/areabench/plugin.hpp), built into
# AREABENCH_PLUGIN_BUILD_DIR and installed into AREABENCH_PLUGIN_INSTALL_DIR (top CMakeLists.txt).
# It links the static areabench libraries it needs (position-independent) and keeps their symbols
# to itself (--exclude-libs, hidden visibility): it exports areabench_plugin() only, so it can
# never interpose on the executable's copies. --no-undefined turns a symbol it misses into a link
# error instead of a dlopen() failure. Its install RPATH keeps the non-system folders it linked
# from (OpenMPI's, for one).
function(areabench_add_plugin name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "SOURCES;LIBRARIES")
  set(target areabench_plugin_${name})
  add_library(${target} MODULE ${arg_SOURCES})
  target_link_libraries(${target} PRIVATE ${arg_LIBRARIES})
  target_link_options(${target} PRIVATE LINKER:--exclude-libs,ALL LINKER:--no-undefined)
  set_target_properties(${target} PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${AREABENCH_PLUGIN_BUILD_DIR}
                                             CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
                                             INSTALL_RPATH_USE_LINK_PATH ON)
  areabench_warnings(${target})
  install(TARGETS ${target} LIBRARY DESTINATION ${AREABENCH_PLUGIN_INSTALL_DIR})
endfunction()
