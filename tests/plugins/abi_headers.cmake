# Copies the areabench public headers (the set cmake/PluginAbi.cmake fingerprints) from ROOT to
# COPY, applies the edit EDIT_FILE: EDIT_FROM -> EDIT_TO (it must occur exactly once) when given,
# and writes the fingerprint of the copy to OUT with cmake/PluginAbi.cmake itself.
#   cmake -DROOT=<source tree> -DCOPY=<scratch> -DOUT=<header> [-DEDIT_FILE=<relative path>
#         -DEDIT_FROM=<text> -DEDIT_TO=<text>] -P abi_headers.cmake
cmake_policy(VERSION 3.25)
include(${ROOT}/cmake/PluginAbi.cmake)
file(REMOVE_RECURSE "${COPY}")
areabench_plugin_abi_headers("${ROOT}" headers)
foreach(h ${headers})
  file(RELATIVE_PATH rel "${ROOT}" "${h}")
  get_filename_component(dir "${COPY}/${rel}" DIRECTORY)
  file(COPY "${h}" DESTINATION "${dir}")
endforeach()
if(EDIT_FILE)
  file(READ "${COPY}/${EDIT_FILE}" text)
  string(REPLACE "${EDIT_FROM}" "@@EDIT@@" marked "${text}")
  string(REGEX MATCHALL "@@EDIT@@" hits "${marked}")
  list(LENGTH hits n)
  if(NOT n EQUAL 1)
    message(FATAL_ERROR "abi_headers.cmake: '${EDIT_FROM}' occurs ${n} times in ${EDIT_FILE} (need exactly once)")
  endif()
  string(REPLACE "${EDIT_FROM}" "${EDIT_TO}" text "${text}")
  file(WRITE "${COPY}/${EDIT_FILE}" "${text}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -DROOT=${COPY} -DOUT=${OUT} -P ${ROOT}/cmake/PluginAbi.cmake
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cmake/PluginAbi.cmake failed on ${COPY}")
endif()
