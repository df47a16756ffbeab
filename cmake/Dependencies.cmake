# Every third-party dependency is found here, and only here. A missing one stops the
# configure step with the Debian package that provides it; scripts/setup.sh installs them all.
# OMPL, NLopt, Ipopt, pagmo2 and MPI are optional (AREABENCH_WITH_*, top-level CMakeLists.txt).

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

# The heavy dependencies, each behind its option (on by default); their solvers are plugins.
if(AREABENCH_WITH_OMPL)
  # OMPL 1.5 ships a lowercase config without an imported target.
  find_package(ompl QUIET)
  areabench_require(OMPL_FOUND "OMPL (or configure with -DAREABENCH_WITH_OMPL=OFF)" "libompl-dev")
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
endif()

if(AREABENCH_WITH_NLOPT)
  # NLopt installs two configs of the same package name: the C library (NLopt::nlopt, on which
  # some C++-only algorithms throw) and, on Debian and from source with NLOPT_CXX, the C++ one
  # (NLopt::nlopt_cxx) in a sibling folder nlopt_cxx/. Prefer the C++ one wherever it is.
  find_package(NLopt CONFIG QUIET)
  set(AREABENCH_NLOPT_CONFIG_DIR "${NLopt_DIR}")
  if(NLopt_FOUND AND NOT TARGET NLopt::nlopt_cxx)
    get_filename_component(_areabench_nlopt_cxx_dir "${NLopt_DIR}/../nlopt_cxx" ABSOLUTE)
    if(EXISTS "${_areabench_nlopt_cxx_dir}/NLoptConfig.cmake")
      include("${_areabench_nlopt_cxx_dir}/NLoptConfig.cmake")
      set(AREABENCH_NLOPT_CONFIG_DIR "${_areabench_nlopt_cxx_dir}")
    endif()
  endif()
  areabench_require(NLopt_FOUND "NLopt (or configure with -DAREABENCH_WITH_NLOPT=OFF)" "libnlopt-cxx-dev")
  if(TARGET NLopt::nlopt_cxx)
    set(AREABENCH_NLOPT_TARGET NLopt::nlopt_cxx)
  else()
    message(WARNING "areabench: only the C NLopt library was found; C++-only algorithms will fail (Debian: libnlopt-cxx-dev)")
    set(AREABENCH_NLOPT_TARGET NLopt::nlopt)
  endif()
endif()

if(AREABENCH_WITH_IPOPT)
  pkg_check_modules(IPOPT QUIET IMPORTED_TARGET ipopt)
  areabench_require(IPOPT_FOUND "Ipopt (or configure with -DAREABENCH_WITH_IPOPT=OFF)" "coinor-libipopt-dev")
endif()

if(AREABENCH_WITH_PAGMO)
  find_package(Pagmo QUIET)
  areabench_require(Pagmo_FOUND "pagmo2 (or configure with -DAREABENCH_WITH_PAGMO=OFF)" "libpagmo-dev")
endif()

# MPI: `mpirun -np K areabench run SUITE` (runs over the ranks) and `--distribute truths` (one run's
# Monte-Carlo truths over the ranks; bench/runner/README.md). OpenMPI refuses to start as root
# without --allow-run-as-root, and more ranks than cores without --oversubscribe: the tests and
# bench/mpi/mpi_study.sh pass both (`mpirun --oversubscribe --allow-run-as-root -np 2 ...`).
if(AREABENCH_WITH_MPI)
  find_package(MPI QUIET COMPONENTS CXX)
  areabench_require(MPI_FOUND "MPI (OpenMPI; or configure with -DAREABENCH_WITH_MPI=OFF)" "libopenmpi-dev openmpi-bin")
endif()

if(AREABENCH_BUILD_TESTS)
  find_package(GTest QUIET)
  areabench_require(GTest_FOUND "GoogleTest" "libgtest-dev")
  include(GoogleTest)
endif()
if(AREABENCH_BUILD_BENCH)
  find_package(benchmark QUIET)
  areabench_require(benchmark_FOUND "Google Benchmark" "libbenchmark-dev")
endif()
