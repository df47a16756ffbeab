cmake_minimum_required(VERSION 3.25)
project(areabench VERSION 0.1.0 LANGUAGES CXX)

# Release unless told otherwise, and only when areabench is the top-level project: benchmark
# numbers from a Debug build are meaningless, but a project that embeds areabench chooses its own.
if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

option(AREABENCH_BUILD_TESTS "Build the GoogleTest suite" ${PROJECT_IS_TOP_LEVEL})
option(AREABENCH_BUILD_BENCH "Build the Google Benchmark binaries" ${PROJECT_IS_TOP_LEVEL})
# Heavy optional dependencies (on by default): OFF leaves out the solver (ga, nlopt, ipopt, ompl)
# or the MPI back end of `areabench run`, and the configure step does not look for the library.
option(AREABENCH_WITH_OMPL "Build the ompl solver (OMPL)" ON)
option(AREABENCH_WITH_IPOPT "Build the ipopt solver (Ipopt)" ON)
option(AREABENCH_WITH_PAGMO "Build the ga solver (pagmo2)" ON)
option(AREABENCH_WITH_NLOPT "Build the nlopt solver (NLopt)" ON)
option(AREABENCH_WITH_MPI "Build the MPI back end of `areabench run` (OpenMPI)" ON)
option(AREABENCH_WITH_NETCDF "Build the NetCDF reader of `areabench import netcdf` (libnetcdf)" ON)
# The Python module `areabench` (python/README.md): AUTO builds it when the Python 3 development
# files and pybind11 are found, ON fails without them, OFF skips it.
set(AREABENCH_WITH_PYTHON AUTO CACHE STRING "Build the Python module areabench (AUTO, ON, OFF)")
set_property(CACHE AREABENCH_WITH_PYTHON PROPERTY STRINGS AUTO ON OFF)
# Where `cmake --install` puts the package folder areabench/, relative to the prefix (a
# site-packages-like folder: /usr's is on Debian's sys.path, any other goes into PYTHONPATH).
set(AREABENCH_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING
    "Install folder of the Python package areabench, relative to the prefix")
include(GNUInstallDirs)
# The solvers of pagmo2, OMPL, Ipopt and NLopt are plugins (MODULE libraries, solvers/), dlopen()ed
# when first made (core/include/areabench/plugin.hpp): here in the build tree, and under the
# install prefix. The static libraries are position-independent because the plugins link them;
# -fno-semantic-interposition keeps the inlining of a non-PIC build.
set(AREABENCH_PLUGIN_BUILD_DIR ${PROJECT_BINARY_DIR}/lib/areabench/plugins)
set(AREABENCH_PLUGIN_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/areabench/plugins)  # relative to the prefix
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
add_compile_options($<$<COMPILE_LANG_AND_ID:CXX,GNU,Clang>:-fno-semantic-interposition>)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(Dependencies)
include(Warnings)
include(Plugins)
include(areabenchSolverPlugin)  # areabench_add_solver_plugin(), also installed for find_package users

if(AREABENCH_BUILD_TESTS)
  enable_testing()
endif()

# Order follows the dependency graph: core <- objectives <- problems <- solvers <- bench runner <- cli.
add_subdirectory(core)
add_subdirectory(objectives)
add_subdirectory(io)
add_subdirectory(problems)
add_subdirectory(solvers)
add_subdirectory(protocol)
add_subdirectory(bench)
add_subdirectory(cli)
add_subdirectory(python)
if(AREABENCH_BUILD_TESTS)
  add_subdirectory(tests)
endif()

# `cmake --install`: the command, every areabench_* library with its public headers and
# areabenchConfig.cmake (targets areabench::core, areabench::oa, ...). cmake/Install.cmake finds the
# libraries itself, so a library added in any folder is installed and exported without a line.
include(Install)
