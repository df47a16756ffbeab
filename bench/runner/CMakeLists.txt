# areabench_runner: suites, run execution (forked children), the SQLite results database,
# compare, report (gnuplot), MPI distribution and the instance generator. See README.md.
file(GLOB AREABENCH_RUNNER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)

# The report's front-end (issue 21), embedded in the library so that `areabench report` needs no
# file at run time: ECharts from the npm registry (web/package.json, pinned by package-lock.json;
# installed into the build tree at configure time, never loaded from a CDN by the page), and our
# own web/report.js and web/report.css. Every report folder gets a copy in assets/.
set(AREABENCH_WEB_BUILD_DIR ${CMAKE_BINARY_DIR}/web)
configure_file(web/package.json ${AREABENCH_WEB_BUILD_DIR}/package.json COPYONLY)
configure_file(web/package-lock.json ${AREABENCH_WEB_BUILD_DIR}/package-lock.json COPYONLY)
file(SHA256 ${CMAKE_CURRENT_SOURCE_DIR}/web/package-lock.json _areabench_web_lock)
set(_areabench_echarts ${AREABENCH_WEB_BUILD_DIR}/node_modules/echarts/dist/echarts.min.js)
set(_areabench_web_stamp ${AREABENCH_WEB_BUILD_DIR}/installed.stamp)
set(_areabench_web_installed "")
if(EXISTS ${_areabench_web_stamp})
  file(READ ${_areabench_web_stamp} _areabench_web_installed)
endif()
if(NOT EXISTS ${_areabench_echarts} OR NOT _areabench_web_installed STREQUAL _areabench_web_lock)
  find_program(AREABENCH_NPM npm)
  if(NOT AREABENCH_NPM)
    message(FATAL_ERROR "npm not found: the HTML report's charting library (ECharts, bench/runner/web/package.json) "
                        "comes from the npm registry. Install it with `apt-get install npm` (scripts/setup.sh does).")
  endif()
  message(STATUS "Installing the report's front-end packages (npm ci) into ${AREABENCH_WEB_BUILD_DIR}")
  execute_process(COMMAND ${AREABENCH_NPM} ci --no-audit --no-fund --loglevel=error
                  WORKING_DIRECTORY ${AREABENCH_WEB_BUILD_DIR} RESULT_VARIABLE _areabench_npm_rc)
  if(NOT _areabench_npm_rc EQUAL 0 OR NOT EXISTS ${_areabench_echarts})
    message(FATAL_ERROR "npm ci in ${AREABENCH_WEB_BUILD_DIR} failed (${_areabench_npm_rc}): the report needs ECharts "
                        "from the npm registry (bench/runner/web/package-lock.json)")
  endif()
  file(WRITE ${_areabench_web_stamp} "${_areabench_web_lock}")
endif()
set(_areabench_assets_cpp ${CMAKE_CURRENT_BINARY_DIR}/report_assets_data.cpp)
add_custom_command(
  OUTPUT ${_areabench_assets_cpp}
  COMMAND ${CMAKE_COMMAND} -DOUT=${_areabench_assets_cpp} -DNAMESPACE=areabench::runner::assets
          "-DFILES=echarts_js=${_areabench_echarts}|report_js=${CMAKE_CURRENT_SOURCE_DIR}/web/report.js|report_css=${CMAKE_CURRENT_SOURCE_DIR}/web/report.css"
          -P ${PROJECT_SOURCE_DIR}/cmake/EmbedFiles.cmake
  DEPENDS ${_areabench_echarts} web/report.js web/report.css ${PROJECT_SOURCE_DIR}/cmake/EmbedFiles.cmake
  COMMENT "Embedding the report's front-end (ECharts, report.js, report.css)" VERBATIM)
add_library(areabench_runner STATIC ${AREABENCH_RUNNER_SOURCES} ${_areabench_assets_cpp})
target_include_directories(areabench_runner PUBLIC include)
target_link_libraries(areabench_runner PUBLIC areabench_all
                      PRIVATE nlohmann_json::nlohmann_json SQLite::SQLite3 Threads::Threads fmt::fmt)
# MPI is optional (AREABENCH_WITH_MPI); only mpi.cpp knows (the other sources keep their flags).
# The MPI calls are a plugin (plugins/mpi.cpp, cmake/Plugins.cmake) that mpi::start() loads only
# under an MPI launcher (areabench_core for the headers only: it uses no areabench code).
if(AREABENCH_WITH_MPI)
  areabench_add_plugin(mpi SOURCES plugins/mpi.cpp LIBRARIES areabench_core MPI::MPI_CXX ${CMAKE_DL_LIBS})
  target_include_directories(areabench_plugin_mpi PRIVATE include)
  add_dependencies(areabench_runner areabench_plugin_mpi)
  set_source_files_properties(src/mpi.cpp PROPERTIES COMPILE_DEFINITIONS AREABENCH_WITH_MPI=1)
else()
  set_source_files_properties(src/mpi.cpp PROPERTIES COMPILE_DEFINITIONS AREABENCH_WITH_MPI=0)
endif()
areabench_warnings(areabench_runner)
