# ctest script (see CMakeLists.txt): install, build the consumer, run it, cross-check the numbers.
set(prefix ${WORK_DIR}/prefix)
file(REMOVE_RECURSE ${WORK_DIR})

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  set(out "${out}" PARENT_SCOPE)
  set(err "${err}" PARENT_SCOPE)
endfunction()

run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
foreach(f bin/areabench include/areabench/version.hpp include/areabench/solvers/lookback.hpp include/areabench/solvers/ga.hpp
          include/areabench/oa/oa.hpp include/areabench/tl/linear_tl.hpp)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "not installed: ${prefix}/${f}")
  endif()
endforeach()
# Only the public solver headers: no solver source folder (lookback/, common/...) under include/.
file(GLOB stray LIST_DIRECTORIES true RELATIVE ${prefix}/include ${prefix}/include/*)
list(REMOVE_ITEM stray areabench)
if(stray)
  message(FATAL_ERROR "unexpected entries in ${prefix}/include: ${stray}")
endif()
# Every plugin of the build (solvers, NetCDF, MPI) is installed.
file(GLOB plugins RELATIVE ${BUILD_PLUGIN_DIR} ${BUILD_PLUGIN_DIR}/areabench_plugin_*.so)
if(NOT plugins)
  message(FATAL_ERROR "no plugin in ${BUILD_PLUGIN_DIR}")
endif()
foreach(p ${plugins})
  if(NOT EXISTS ${prefix}/${PLUGIN_DIR}/${p})
    message(FATAL_ERROR "not installed: ${prefix}/${PLUGIN_DIR}/${p}")
  endif()
endforeach()
file(GLOB_RECURSE config ${prefix}/*/areabenchConfig.cmake)
if(NOT config)
  message(FATAL_ERROR "areabenchConfig.cmake not installed under ${prefix}")
endif()

set(launcher)
if(LAUNCHER)
  set(launcher -DCMAKE_CXX_COMPILER_LAUNCHER=${LAUNCHER})
endif()
run(${CMAKE_COMMAND} -S ${CONSUMER_DIR} -B ${WORK_DIR}/build -G ${GENERATOR} -DCMAKE_CXX_COMPILER=${CXX} ${launcher}
    -DCMAKE_PREFIX_PATH=${prefix})
run(${CMAKE_COMMAND} --build ${WORK_DIR}/build)

# The installed command's value for a path (JSON, shortest round-trip text) ...
run(${prefix}/bin/areabench evaluate ${INSTANCE} --path 5,25,45,65,45,25,5 --json)
string(JSON cli_value GET "${out}" objectives svp_variance.reduction value)
# ... must be exactly what the consumer computes through the installed libraries. A program outside
# the install prefix finds the installed plugins through AREABENCH_PLUGIN_DIR.
run(${CMAKE_COMMAND} -E env AREABENCH_PLUGIN_DIR=${prefix}/${PLUGIN_DIR}
    ${WORK_DIR}/build/consumer ${INSTANCE} ${WITH_PAGMO} ${cli_value})
message(STATUS "consumer output:\n${out}")
if(NOT out MATCHES "build type: <empty>")
  message(FATAL_ERROR "the consumer's CMAKE_BUILD_TYPE was changed by find_package(areabench)")
endif()
run(${prefix}/bin/areabench --version)
if(NOT out MATCHES "^areabench [0-9]+\\.[0-9]+\\.[0-9]+ \\(commit ")
  message(FATAL_ERROR "unexpected --version: ${out}")
endif()

# The installed command finds the installed plugins by itself (../lib/areabench/plugins next to
# bin/), with no AREABENCH_PLUGIN_DIR.
if(WITH_PAGMO)
  run(${CMAKE_COMMAND} -E env --unset=AREABENCH_PLUGIN_DIR LD_DEBUG=files ${prefix}/bin/areabench solve ${INSTANCE}
      --solver ga:pop=10 --max-evals 60 --json)
  string(JSON status GET "${out}" status)
  if(NOT status MATCHES "^(feasible|timeout)$")
    message(FATAL_ERROR "installed areabench solve --solver ga: status ${status}\n${out}")
  endif()
  string(FIND "${err}" "file=${prefix}/${PLUGIN_DIR}/areabench_plugin_pagmo.so" at)
  if(at LESS 0)
    message(FATAL_ERROR "the installed areabench did not load ${prefix}/${PLUGIN_DIR}/areabench_plugin_pagmo.so")
  endif()
endif()

# The installed Python module (python/README.md): the same value as the installed command, and
# the installed plugins found from the module's own location (no AREABENCH_PLUGIN_DIR).
if(PYTHON)
  set(script "import areabench, json, sys
p = areabench.Problem(sys.argv[1])
v = p.evaluate([5, 25, 45, 65, 45, 25, 5])['value']
assert v == float(sys.argv[2]), (v, sys.argv[2])
d = [x for x in areabench.plugin_search_path()][0]
assert d == sys.argv[3], (d, sys.argv[3])
if sys.argv[4] in ('ON', 'TRUE', '1'):
    r = areabench.solve(p, 'ga', pop=10, max_evals=60)
    assert r['status'] in ('feasible', 'timeout'), r
print('python module ok', v, d)")
  run(${CMAKE_COMMAND} -E env --unset=AREABENCH_PLUGIN_DIR PYTHONPATH=${prefix}/${PYTHON_DIR}
      ${PYTHON} -c "${script}" ${INSTANCE} ${cli_value} ${prefix}/${PLUGIN_DIR} ${WITH_PAGMO})
  message(STATUS "${out}")
endif()

# The plugin SDK (solvers/README.md): examples/cpp_plugin built against the installed package
# only (find_package(areabench) + areabench_add_solver_plugin), then used by the installed command
# through --plugin, through AREABENCH_PLUGIN_DIR, and from a suite through run + compare, beside
# lookback.
file(GLOB_RECURSE found ${prefix}/*/cmake/areabench/areabenchSolverPlugin.cmake)
if(NOT found)
  message(FATAL_ERROR "areabenchSolverPlugin.cmake not installed under ${prefix}")
endif()
set(pbuild ${WORK_DIR}/plugin-build)
run(${CMAKE_COMMAND} -S ${EXAMPLE_DIR} -B ${pbuild} -G ${GENERATOR} -DCMAKE_CXX_COMPILER=${CXX} ${launcher}
    -DCMAKE_PREFIX_PATH=${prefix})
run(${CMAKE_COMMAND} --build ${pbuild})
set(plugin ${pbuild}/areabench_solver_random_path.so)
if(NOT EXISTS ${plugin})
  message(FATAL_ERROR "the example plugin was not built: ${plugin}")
endif()
function(check_summary what max_evals)
  string(JSON status GET "${out}" status)
  string(JSON evals GET "${out}" evaluations)
  string(JSON n LENGTH "${out}" path_m)
  if(NOT status MATCHES "^(feasible|timeout)$" OR evals LESS 1 OR evals GREATER ${max_evals} OR n LESS 2)
    message(FATAL_ERROR "${what}: status ${status}, ${evals} evaluations, ${n} depths\n${out}")
  endif()
  message(STATUS "${what}: ${status}, ${evals} evaluations")
endfunction()
run(${CMAKE_COMMAND} -E env --unset=AREABENCH_PLUGIN_DIR ${prefix}/bin/areabench solve ${INSTANCE} --solver random_path
    --plugin ${plugin} --max-evals 200 --json)
check_summary("solve --plugin" 200)
run(${CMAKE_COMMAND} -E env AREABENCH_PLUGIN_DIR=${pbuild} ${prefix}/bin/areabench solve ${INSTANCE}
    --solver random_path:paths=30 --json)
check_summary("AREABENCH_PLUGIN_DIR" 30)
run(${CMAKE_COMMAND} -E env AREABENCH_PLUGIN_DIR=${pbuild} ${prefix}/bin/areabench list solvers --json)
string(JSON n LENGTH "${out}")
math(EXPR last "${n} - 1")
set(listed FALSE)
foreach(i RANGE ${last})
  string(JSON name GET "${out}" ${i} name)
  if(name STREQUAL "random_path")
    string(JSON from GET "${out}" ${i} plugin)
    set(listed TRUE)
  endif()
endforeach()
if(NOT listed OR NOT from MATCHES "areabench_solver_random_path.so$")
  message(FATAL_ERROR "list solvers does not show random_path from its plugin:\n${out}")
endif()
# A suite that names the plugin (relative to the suite file) and runs it beside lookback.
file(COPY ${plugin} DESTINATION ${WORK_DIR}/suite/plugins)
file(WRITE ${WORK_DIR}/suite/plugin-suite.json "{
  \"name\": \"plugin-smoke\",
  \"seed\": 3,
  \"repetitions\": 2,
  \"budget\": {\"time_s\": 10},
  \"plugins\": [\"plugins/areabench_solver_random_path.so\"],
  \"instances\": [\"${INSTANCE}\"],
  \"problems\": [\"svp_path\"],
  \"solvers\": [\"random_path:paths=300\", \"lookback:n=2\"]
}
")
run(${CMAKE_COMMAND} -E env --unset=AREABENCH_PLUGIN_DIR ${prefix}/bin/areabench run ${WORK_DIR}/suite/plugin-suite.json
    --db ${WORK_DIR}/suite/results.sqlite --no-progress-bar)
run(${prefix}/bin/areabench compare --db ${WORK_DIR}/suite/results.sqlite)
message(STATUS "compare:\n${out}")
# Both rows of the first table carry a value: random_path:paths=300 twice (stochastic:
# repetitions), lookback:n=2 once.
foreach(row "`random_path:paths=300` \\| 2 \\| feasible:2" "`lookback:n=2` \\| 1 \\| (feasible|optimal):1")
  if(NOT out MATCHES "\\| ${row} \\| [0-9]")
    message(FATAL_ERROR "compare does not show the row '${row}' with a value:\n${out}")
  endif()
endforeach()
run(${prefix}/bin/areabench compare --db ${WORK_DIR}/suite/results.sqlite --format json)
string(JSON cmp_len LENGTH "${out}")
message(STATUS "compare --format json: ${cmp_len} top-level entries")
