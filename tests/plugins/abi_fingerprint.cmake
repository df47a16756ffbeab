# ctest script (tests/plugins/CMakeLists.txt): the plugin ABI fingerprint follows the headers.
# An untouched copy of the public headers gives this build's value (BUILT, the generated
# areabench/plugin_abi.hpp); a changed plugin function signature in any of them gives another one,
# so the loader refuses a plugin compiled before the change without anybody bumping a number.
cmake_policy(VERSION 3.25)

function(fingerprint out)  # ARGN: EDIT_FILE EDIT_FROM EDIT_TO, or nothing
  set(args)
  if(ARGN)
    list(GET ARGN 0 f)
    list(GET ARGN 1 from)
    list(GET ARGN 2 to)
    set(args -DEDIT_FILE=${f} -DEDIT_FROM=${from} -DEDIT_TO=${to})
  endif()
  execute_process(COMMAND ${CMAKE_COMMAND} -DROOT=${ROOT} -DCOPY=${WORK}/tree -DOUT=${WORK}/plugin_abi.hpp ${args}
                          -P ${CMAKE_CURRENT_LIST_DIR}/abi_headers.cmake RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "abi_headers.cmake failed: ${err}")
  endif()
  file(READ ${WORK}/plugin_abi.hpp text)
  string(REGEX MATCH "kPluginHeadersHash = 0x[0-9a-f]+" v "${text}")
  set(${out} "${v}" PARENT_SCOPE)
endfunction()

file(READ ${BUILT} text)
string(REGEX MATCH "kPluginHeadersHash = 0x[0-9a-f]+" built "${text}")
if(NOT built)
  message(FATAL_ERROR "no fingerprint in ${BUILT}")
endif()
fingerprint(same)
if(NOT same STREQUAL built)
  message(FATAL_ERROR "an untouched copy of the headers gives '${same}', the build has '${built}'")
endif()
message(STATUS "build: ${built}")
# Each edit: a plugin-facing signature (solver factory, table entry, plugin function, a type that
# crosses the boundary).
set(edits
  "solvers/ga/include/areabench/solvers/ga.hpp|make_ga(const GaOptions& o)|make_ga(GaOptions o)"
  "core/include/areabench/plugin.hpp|(*make)(const void* options)|(*make)(const void* options, int threads)"
  "io/include/areabench/io/netcdf.hpp|GriddedField read_gridded(const std::string& file|GriddedField read_gridded(std::string file"
  "core/include/areabench/solver.hpp|struct SolveOptions {|struct SolveOptions {\n  int added = 0;")
set(seen "${built}")
foreach(e ${edits})
  string(REPLACE "|" ";" parts "${e}")
  list(GET parts 0 f)
  list(GET parts 1 from)
  list(GET parts 2 to)
  string(REPLACE "\\n" "\n" to "${to}")
  fingerprint(v "${f}" "${from}" "${to}")
  message(STATUS "${f}: ${v}")
  if(v IN_LIST seen)
    message(FATAL_ERROR "editing ${f} ('${from}' -> '${to}') left the plugin ABI fingerprint at ${v}")
  endif()
  list(APPEND seen "${v}")
endforeach()
