# The Python module areabench (python/README.md): a pybind11 extension _areabench plus the package
# folder areabench/ (__init__.py). Built into build/python/areabench (PYTHONPATH=build/python),
# installed into <prefix>/${AREABENCH_PYTHON_INSTALL_DIR}/areabench.
string(TOUPPER "${AREABENCH_WITH_PYTHON}" _with)
if(_with STREQUAL "OFF")
  return()
elseif(NOT _with MATCHES "^(AUTO|ON)$")
  message(FATAL_ERROR "AREABENCH_WITH_PYTHON = '${AREABENCH_WITH_PYTHON}': expected AUTO, ON or OFF")
endif()
# Debian's interpreter by default: it sees the apt packages (numpy, pybind11, pytest, scipy), a
# pyenv python3 first on PATH does not. Python3_EXECUTABLE or Python3_ROOT_DIR choose another.
if(NOT Python3_EXECUTABLE AND NOT Python3_ROOT_DIR AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python 3 interpreter of the areabench module")
endif()
set(_required)
if(_with STREQUAL "ON")
  set(_required REQUIRED)
endif()
find_package(Python3 3.8 COMPONENTS Interpreter Development.Module ${_required})
if(Python3_FOUND)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pybind11; print(pybind11.get_cmake_dir())"
                  OUTPUT_VARIABLE _pybind11_dir OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  find_package(pybind11 2.6 CONFIG ${_required} HINTS ${_pybind11_dir})
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "areabench: the Python module is not built (needs the Python 3 development files and pybind11: "
                 "Debian python3-dev pybind11-dev python3-pybind11; AREABENCH_WITH_PYTHON=ON makes this an error)")
  return()
endif()
set(AREABENCH_PYTHON_EXECUTABLE ${Python3_EXECUTABLE} CACHE INTERNAL "interpreter of the areabench module")

pybind11_add_module(areabench_python_module MODULE src/module.cpp src/tasks.cpp src/routing_env.cpp)
set_target_properties(areabench_python_module PROPERTIES OUTPUT_NAME _areabench
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/areabench)
target_link_libraries(areabench_python_module PRIVATE areabench_all areabench_runner nlohmann_json::nlohmann_json)
# The static areabench libraries inside stay private to the module (as in the plugins).
target_link_options(areabench_python_module PRIVATE LINKER:--exclude-libs,ALL)
areabench_warnings(areabench_python_module)
add_dependencies(areabench_python_module areabench)  # tests and examples compare with the command

# The pure-Python part, copied beside the extension (a changed file re-runs the configure step).
set(_py_files __init__.py)
foreach(f ${_py_files})
  configure_file(areabench/${f} ${CMAKE_CURRENT_BINARY_DIR}/areabench/${f} COPYONLY)
endforeach()
list(TRANSFORM _py_files PREPEND areabench/)
install(TARGETS areabench_python_module LIBRARY DESTINATION ${AREABENCH_PYTHON_INSTALL_DIR}/areabench)
install(FILES ${_py_files} DESTINATION ${AREABENCH_PYTHON_INSTALL_DIR}/areabench)
