# Benchmarks: Google Benchmark micro-benchmarks (micro/, pe/) and the suite runner (runner/, always
# built: the CLI links it).
add_subdirectory(runner)
if(AREABENCH_BUILD_BENCH)
  foreach(sub micro pe lookback tl sim routing)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
      add_subdirectory(${sub})
    endif()
  endforeach()
endif()
