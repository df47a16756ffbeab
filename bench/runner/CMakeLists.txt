# areabench_runner: suites, run execution (forked children), the SQLite results database,
# compare, report (gnuplot), MPI distribution and the instance generator. See README.md.
file(GLOB AREABENCH_RUNNER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(areabench_runner STATIC ${AREABENCH_RUNNER_SOURCES})
target_include_directories(areabench_runner PUBLIC include
                           PRIVATE ${PROJECT_SOURCE_DIR}/core/src)  # json_reader.hpp (path-tracking input errors)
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
