# pytest suite of the Python module (python/README.md), run by /usr/bin/python3 -m pytest (Debian
# python3-pytest). Only when the module is built (AREABENCH_WITH_PYTHON, python/CMakeLists.txt).
if(NOT TARGET areabench_python_module)
  return()
endif()
add_test(NAME python.api
         COMMAND ${AREABENCH_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(python.api PROPERTIES TIMEOUT 300
  ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;AREABENCH_CLI=$<TARGET_FILE:areabench>;AREABENCH_SOURCE_DIR=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1")
