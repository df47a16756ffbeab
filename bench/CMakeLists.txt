# Benchmarks: Google Benchmark micro-benchmarks (micro/, pe/) and, later, the suite runner.
if(AREABENCH_BUILD_BENCH)
  foreach(sub micro pe)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
      add_subdirectory(${sub})
    endif()
  endforeach()
endif()
