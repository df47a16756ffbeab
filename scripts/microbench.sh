#!/usr/bin/env bash
# Builds and runs every Google Benchmark binary under BUILD/bench/ (bench_*), writing one JSON
# report per binary to results/microbench/NAME.json (Google Benchmark's JSON format, with its
# context: host, CPU, caches, build type).
#
#   scripts/microbench.sh [BUILD_DIR] [benchmark flags...]
#   scripts/microbench.sh build --benchmark_min_time=0.2 --benchmark_filter=OA
#
# BUILD_DIR defaults to build/ (configured as Release if it does not exist yet).
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=build
if [[ $# -gt 0 && $1 != --* ]]; then BUILD=$1; shift; fi
if [[ ! -f "$BUILD/build.ninja" ]]; then
  cmake -S . -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release -DAREABENCH_BUILD_BENCH=ON
fi
ninja -C "$BUILD" -j"$(nproc)"
mkdir -p results/microbench
mapfile -t BINS < <(find "$BUILD/bench" -type f -name 'bench_*' -perm -u+x | sort)
if [[ ${#BINS[@]} -eq 0 ]]; then
  echo "microbench: no bench_* binaries under $BUILD/bench (configure with -DAREABENCH_BUILD_BENCH=ON)" >&2
  exit 1
fi
for b in "${BINS[@]}"; do
  name=$(basename "$b")
  echo "== $name -> results/microbench/$name.json" >&2
  "$b" --benchmark_format=json "$@" > "results/microbench/$name.json"
done
echo "microbench: ${#BINS[@]} binaries, reports in results/microbench/" >&2
