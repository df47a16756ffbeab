#pragma once
// Heap allocations of the whole process, for the allocs_per_eval counters. The counting malloc,
// calloc and realloc (bench/common/src/count_allocations.cpp, glibc: the binary's definitions
// interpose the library's) are linked into a benchmark through the object library
// areabench_bench_allocations.

namespace areabench::bench {

// malloc + calloc + realloc calls since the process started (every thread).
long long heap_allocations();

}  // namespace areabench::bench
