# Benchmarks: the suite runner (runner/, always built: the CLI links it) and the Google Benchmark
# binaries (every other subfolder with a CMakeLists.txt, picked up without a line here).
add_subdirectory(runner)
if(AREABENCH_BUILD_BENCH)
  file(GLOB _areabench_bench_dirs LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
  foreach(_dir ${_areabench_bench_dirs})
    if(IS_DIRECTORY ${_dir} AND EXISTS ${_dir}/CMakeLists.txt AND NOT _dir STREQUAL ${CMAKE_CURRENT_SOURCE_DIR}/runner)
      add_subdirectory(${_dir})
    endif()
  endforeach()
endif()
