# Copies areabench's core public headers (ROOT/core/include) to COPY and applies EDITS, a list of
# "relative/file.hpp|from|to" items separated by "@@" (each `from` must occur exactly once; "\n" in `to` is a
# newline, "@SEMI@" a ';'). The copy stands for the headers of another areabench build: tests/plugins compiles
# plugins (and core/src/plugin_abi_guard.cpp) against it.
#   cmake -DROOT=<source tree> -DCOPY=<folder> "-DEDITS=<items>" -DSTAMP=<file> -P edit_headers.cmake
cmake_policy(VERSION 3.25)
file(REMOVE_RECURSE "${COPY}")
file(COPY "${ROOT}/core/include/" DESTINATION "${COPY}")
string(REPLACE "@@" ";" EDITS "${EDITS}")
foreach(e ${EDITS})
  string(REPLACE "|" ";" parts "${e}")
  list(GET parts 0 f)
  list(GET parts 1 from)
  list(GET parts 2 to)
  string(REPLACE "\\n" "\n" to "${to}")
  string(REPLACE "@SEMI@" ";" to "${to}")  # a ';' cannot cross the command line of a list
  file(READ "${COPY}/${f}" text)
  string(REPLACE "${from}" "<<EDIT>>" marked "${text}")
  string(REGEX MATCHALL "<<EDIT>>" hits "${marked}")
  list(LENGTH hits n)
  if(NOT n EQUAL 1)
    message(FATAL_ERROR "edit_headers.cmake: '${from}' occurs ${n} times in ${f} (need exactly once)")
  endif()
  string(REPLACE "${from}" "${to}" text "${text}")
  file(WRITE "${COPY}/${f}" "${text}")
endforeach()
if(STAMP)
  file(TOUCH "${STAMP}")
endif()
