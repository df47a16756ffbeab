# cmake -DEXE=<areabench> -DHELP2MAN=<help2man or empty> -DMAN=<out .1> -DCOMPLETION=<out> -P Docs.cmake
# Writes the bash completion (`EXE completion bash`) and, with help2man, the man page: the
# top-level --help plus a COMMANDS section holding the --help of every subcommand (nested ones,
# e.g. `export runs`, included), found by reading the "Subcommands:" list of each help text.
cmake_minimum_required(VERSION 3.20)
get_filename_component(_dir ${COMPLETION} DIRECTORY)
file(MAKE_DIRECTORY ${_dir})
execute_process(COMMAND ${EXE} completion bash OUTPUT_VARIABLE _completion RESULT_VARIABLE _rc)
if(NOT _rc EQUAL 0)
  message(FATAL_ERROR "${EXE} completion bash failed (${_rc})")
endif()
file(WRITE ${COMPLETION}.tmp "${_completion}")
file(RENAME ${COMPLETION}.tmp ${COMPLETION})
if(NOT HELP2MAN)
  return()
endif()

# Subcommand names listed in a help text.
function(_subcommands help out)
  set(names)
  string(REGEX MATCH "\n(SUBCOMMANDS|Subcommands):\n.*" block "${help}")
  string(REPLACE "\n" ";" lines "${block}")
  foreach(line ${lines})
    if(line MATCHES "^  ([a-z][a-z0-9-]*)( |$)")
      list(APPEND names ${CMAKE_MATCH_1})
    endif()
  endforeach()
  set(${out} ${names} PARENT_SCOPE)
endfunction()

set(_sections "[COMMANDS]\n")
execute_process(COMMAND ${EXE} --help OUTPUT_VARIABLE _top)
_subcommands("${_top}" _queue)
while(_queue)
  list(POP_FRONT _queue _cmd)
  string(REPLACE " " ";" _args "${_cmd}")
  execute_process(COMMAND ${EXE} ${_args} --help OUTPUT_VARIABLE _help RESULT_VARIABLE _rc)
  if(NOT _rc EQUAL 0)
    message(FATAL_ERROR "${EXE} ${_cmd} --help failed (${_rc})")
  endif()
  _subcommands("${_help}" _nested)
  foreach(n ${_nested})
    list(APPEND _queue "${_cmd} ${n}")
  endforeach()
  string(REPLACE "${EXE}" "areabench" _help "${_help}")  # CLI11 prints argv[0] in "Usage:"
  # roff: a leading dot or quote would be a request; backslashes escaped.
  string(REPLACE "\\" "\\e" _help "${_help}")
  string(REGEX REPLACE "\n([.'])" "\n\\\\&\\1" _help "${_help}")
  string(APPEND _sections ".SS \"areabench ${_cmd}\"\n.nf\n${_help}\n.fi\n")
endwhile()
get_filename_component(_mandir ${MAN} DIRECTORY)
file(MAKE_DIRECTORY ${_mandir})
file(WRITE ${MAN}.h2m "${_sections}")
execute_process(COMMAND ${HELP2MAN} --no-info --no-discard-stderr --section 1
                        --name "benchmark optimisation solvers on AUV sampling problems (Wang, MIT 2007)"
                        --include ${MAN}.h2m --output ${MAN}.tmp ${EXE}
                RESULT_VARIABLE _rc ERROR_VARIABLE _err)
if(NOT _rc EQUAL 0)
  message(FATAL_ERROR "help2man failed (${_rc}): ${_err}")
endif()
file(RENAME ${MAN}.tmp ${MAN})
