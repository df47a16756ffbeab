#!/usr/bin/env bash
# Regenerates the reference report in results/reference/: a full run of the default suite on
# this machine (fresh database), then `compare` (Markdown, CSV, JSON) and `report` (HTML, figures).
#
#   scripts/reference_report.sh [BUILD_DIR]      (default build/; about 10 minutes on 2 cores)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${1:-build}
if [[ ! -f "$BUILD/build.ninja" ]]; then cmake -S . -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release; fi
ninja -C "$BUILD" areabench
AB="$BUILD/cli/areabench"
DB=results/reference.sqlite
rm -f "$DB" "$DB-wal" "$DB-shm"
"$AB" run instances/suites/default.json --db "$DB" --no-progress-bar
rm -rf results/reference
"$AB" report --db "$DB" --out results/reference
"$AB" compare --db "$DB" --format csv > results/reference/compare.csv
"$AB" compare --db "$DB" --format json > results/reference/compare.json
echo "reference report: results/reference/index.html, results/reference/summary.md"
