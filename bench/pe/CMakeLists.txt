# bench_pe: Google Benchmark of one PE range step and full solves.
add_executable(bench_pe bench_pe.cpp)
target_link_libraries(bench_pe PRIVATE areabench_pe areabench_bench_common benchmark::benchmark)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(bench_pe PRIVATE -Wall -Wextra)
endif()
