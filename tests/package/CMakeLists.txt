# The installable package: install this build into a temporary prefix, build a separate consumer
# project against it with find_package(areabench) (no CMAKE_BUILD_TYPE given: areabench must not
# force one), run it, and check the installed command and plugins; then build the out-of-tree
# solver plugin examples/cpp_plugin against the prefix and use it from the installed command
# (--plugin, AREABENCH_PLUGIN_DIR, a suite through run + compare) (install_and_consume.cmake).
add_test(NAME package.install_and_consume
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work
                 -DCONSUMER_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer -DEXAMPLE_DIR=${PROJECT_SOURCE_DIR}/examples/cpp_plugin
                 -DINSTANCE=${PROJECT_SOURCE_DIR}/instances/small.json
                 -DGENERATOR=${CMAKE_GENERATOR} -DCXX=${CMAKE_CXX_COMPILER} -DLAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}
                 -DWITH_PAGMO=${AREABENCH_WITH_PAGMO} -DPLUGIN_DIR=${AREABENCH_PLUGIN_INSTALL_DIR}
                 -DBUILD_PLUGIN_DIR=${AREABENCH_PLUGIN_BUILD_DIR}
                 "-DPYTHON=$<$<TARGET_EXISTS:areabench_python_module>:${AREABENCH_PYTHON_EXECUTABLE}>"
                 -DPYTHON_DIR=${AREABENCH_PYTHON_INSTALL_DIR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install_and_consume.cmake)
set_tests_properties(package.install_and_consume PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)
