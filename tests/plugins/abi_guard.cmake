# ctest script (tests/plugins/CMakeLists.txt): the plugin ABI rule's guard can fail. It compiles
# (syntax only) core/src/plugin_abi_guard.cpp against this build's headers and against a copy
# with comments edited and a function added (both must compile: no bump needed), then against a
# copy where SolveOptions gained a member (must fail, asking for the major bump).
cmake_policy(VERSION 3.25)
string(REPLACE "@@" ";" SYSTEM_INCLUDES "${SYSTEM_INCLUDES}")
set(sys)
foreach(d ${SYSTEM_INCLUDES})
  list(APPEND sys -isystem ${d})
endforeach()
function(compile out_rc out_text)  # ARGN: include folders before the build's own
  set(inc)
  foreach(d ${ARGN})
    list(APPEND inc -I${d})
  endforeach()
  execute_process(COMMAND ${CXX} -std=c++20 -fsyntax-only ${inc} -I${CORE_INCLUDE} -I${GENERATED_INCLUDE} ${sys} ${SOURCE}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE o ERROR_VARIABLE e)
  set(${out_rc} ${rc} PARENT_SCOPE)
  set(${out_text} "${o}${e}" PARENT_SCOPE)
endfunction()
foreach(v IN ITEMS "" "${EDITED}")
  compile(rc text ${v})
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "plugin_abi_guard.cpp does not compile against '${v}' (a comment edit must need no bump):\n${text}")
  endif()
endforeach()
compile(rc text ${LAYOUT})
if(rc EQUAL 0)
  message(FATAL_ERROR "plugin_abi_guard.cpp compiled although SolveOptions changed layout with no ABI bump")
endif()
if(NOT text MATCHES "bump kPluginAbiMajor" OR NOT text MATCHES "LayoutDigestIs<[0-9]+>")
  message(FATAL_ERROR "the guard failed without asking for the bump and printing the digest:\n${text}")
endif()
message(STATUS "layout change refused as expected")
