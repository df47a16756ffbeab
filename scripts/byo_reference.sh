#!/usr/bin/env bash
# The bring-your-own-solver reference (issue 20, item 4): one results database in which a C++
# plugin solver (examples/cpp_plugin, random_path, loaded with the suite's "plugins"), a pipe
# solver in plain numpy (examples/pipe, the (1+1)-ES) and scipy's differential evolution through
# the Python module (examples/python/de_suite.py) run beside lookback, lookback:n=2 and ga on the
# same tasks and budget; `compare` then writes results/byo/summary.md and results/byo/compare.csv.
#
#   scripts/byo_reference.sh [BUILD_DIR]   (default build/; about 3 minutes on 2 quiet cores)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${1:-build}
if [[ ! -f "$BUILD/build.ninja" ]]; then cmake -S . -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release; fi
ninja -C "$BUILD" areabench areabench_solver_random_path areabench_python_module
AB="$BUILD/cli/areabench"
PLUGIN="$(realpath "$BUILD/tests/plugins/example/areabench_solver_random_path.so")"
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
SUITE="$WORK/byo-reference.json"
ROOT=$(pwd)
cat > "$SUITE" <<JSON
{
  "name": "byo-reference",
  "seed": 1,
  "repetitions": 5,
  "budget": {"time_s": 20, "evaluations": 500},
  "instances": ["$ROOT/instances/fig7-10.json", "$ROOT/instances/small.json", "$ROOT/instances/mb06-b5.json"],
  "problems": ["svp_path"],
  "plugins": ["$PLUGIN"],
  "solvers": [
    "lookback", "lookback:n=2", "ga", "random_path",
    {"external": {"name": "one_plus_one_es", "version": "1",
                  "command": ["/usr/bin/python3", "$ROOT/examples/pipe/one_plus_one_es.py"]}}
  ]
}
JSON
DB="$WORK/byo.sqlite"
"$AB" run "$SUITE" --db "$DB" --no-progress-bar
PYTHONPATH="$BUILD/python" /usr/bin/python3 examples/python/de_suite.py "$SUITE" --db "$DB"
mkdir -p results/byo
"$AB" compare --db "$DB" --format md --out results/byo/summary.md
"$AB" compare --db "$DB" --format csv --out results/byo/compare.csv
echo "results/byo/summary.md and results/byo/compare.csv written"
