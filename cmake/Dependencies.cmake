# Every third-party dependency is found here, and only here. A missing one stops the
# configure step with the Debian package that provides it; scripts/setup.sh installs them all.

macro(areabench_require found what package)
  if(NOT ${found})
    message(FATAL_ERROR "areabench: ${what} not found. Install it with: apt-get install ${package}  "
                        "(or run scripts/setup.sh, which installs every dependency)")
  endif()
endmacro()

find_package(PkgConfig QUIET)
areabench_require(PKG_CONFIG_FOUND "pkg-config" "pkg-config")

find_package(Eigen3 3.4 QUIET NO_MODULE)
areabench_require(Eigen3_FOUND "Eigen 3.4" "libeigen3-dev")

find_package(nlohmann_json 3.10 QUIET)
areabench_require(nlohmann_json_FOUND "nlohmann-json" "nlohmann-json3-dev")

find_package(CLI11 QUIET)
areabench_require(CLI11_FOUND "CLI11" "libcli11-dev")

find_package(fmt QUIET)
areabench_require(fmt_FOUND "fmt" "libfmt-dev")

find_package(Boost 1.74 QUIET)
areabench_require(Boost_FOUND "Boost.Graph headers" "libboost-graph-dev")

find_package(SQLite3 QUIET)
areabench_require(SQLite3_FOUND "SQLite 3" "libsqlite3-dev")

find_package(Threads REQUIRED)

# OMPL 1.5 ships a lowercase config without an imported target.
find_package(ompl QUIET)
areabench_require(OMPL_FOUND "OMPL" "libompl-dev")
if(NOT TARGET areabench::ompl)
  add_library(areabench::ompl INTERFACE IMPORTED)
  target_include_directories(areabench::ompl SYSTEM INTERFACE ${OMPL_INCLUDE_DIRS})
  # omplConfig also lists Boost dev links (libboost_filesystem.so, libboost_system.so) that Debian
  # may not install; libompl.so names its own runtime Boost libraries, so missing files are dropped.
  set(_areabench_ompl_libs)
  foreach(_lib ${OMPL_LIBRARIES})
    if(NOT IS_ABSOLUTE "${_lib}" OR EXISTS "${_lib}")
      list(APPEND _areabench_ompl_libs "${_lib}")
    endif()
  endforeach()
  target_link_libraries(areabench::ompl INTERFACE ${_areabench_ompl_libs})
endif()

# The plain find_package(NLopt) resolves to the C library, on which some C++ algorithms throw.
find_package(NLopt CONFIG QUIET PATHS /usr/lib/x86_64-linux-gnu/cmake/nlopt_cxx NO_DEFAULT_PATH)
areabench_require(NLopt_FOUND "NLopt (C++)" "libnlopt-cxx-dev")

pkg_check_modules(IPOPT QUIET IMPORTED_TARGET ipopt)
areabench_require(IPOPT_FOUND "Ipopt" "coinor-libipopt-dev")

find_package(Pagmo QUIET)
areabench_require(Pagmo_FOUND "pagmo2" "libpagmo-dev")

find_package(MPI QUIET COMPONENTS CXX)
areabench_require(MPI_FOUND "MPI (OpenMPI)" "libopenmpi-dev openmpi-bin")

if(AREABENCH_BUILD_TESTS)
  find_package(GTest QUIET)
  areabench_require(GTest_FOUND "GoogleTest" "libgtest-dev")
  include(GoogleTest)
endif()
if(AREABENCH_BUILD_BENCH)
  find_package(benchmark QUIET)
  areabench_require(benchmark_FOUND "Google Benchmark" "libbenchmark-dev")
endif()
