#!/usr/bin/env bash
# Regenerates the reference report in results/reference/: a full run of the default suite, of the
# proofs suite (bnb with 60 s per instance, for proven optima), of the graded families suite, of
# routing and of the yoyo parameter grid (linear, SVP, Monte-Carlo) over one of its family points,
# on this machine (fresh database), then `report` (the interactive page, print figures, the
# significance section with critical-difference diagrams) into results/reference/report/ (not
# committed) and the committed summary: summary.md, compare.csv.gz, leaderboard.json.
#
#   scripts/reference_report.sh [--quick] [BUILD_DIR]   (default build/)
#
# On 2 quiet cores (measured 2026-12-19): the default suite 3.3 minutes, proofs 1.6, the families
# suite 31 (its budgets are evaluations, so load changes its times, not its results), the routing
# family 8, the yoyo family 7: about 52 minutes; --quick runs the default and proofs suites only.
# Run it on a quiet machine: the report's times are wall times.
set -euo pipefail
cd "$(dirname "$0")/.."
QUICK=0
if [[ "${1:-}" == "--quick" ]]; then QUICK=1; shift; fi
BUILD=${1:-build}
if [[ ! -f "$BUILD/build.ninja" ]]; then cmake -S . -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release; fi
ninja -C "$BUILD" areabench
AB="$BUILD/cli/areabench"
DB=results/reference.sqlite
rm -f "$DB" "$DB-wal" "$DB-shm"
"$AB" run instances/suites/default.json --db "$DB" --no-progress-bar
"$AB" run instances/suites/proofs.json --db "$DB" --no-progress-bar
if ((QUICK == 0)); then
  "$AB" run instances/suites/families.json --db "$DB" --no-progress-bar
  "$AB" run instances/suites/routing-family.json --db "$DB" --no-progress-bar
  "$AB" run instances/suites/yoyo-family.json --db "$DB" --no-progress-bar
fi
# The full report (interactive page, print figures, compare.json) goes to results/reference/report/,
# which git ignores; git keeps only what a reader needs to check the claims without running
# anything (issue 21): summary.md, compare.csv.gz (gzip -9n: the same bytes for the same table) and
# leaderboard.json, about 1.2 MB.
OUT=results/reference/report
rm -rf "$OUT"
mkdir -p results/reference
"$AB" report --db "$DB" --out "$OUT"
"$AB" compare --db "$DB" --format json > "$OUT/compare.json"
"$AB" compare --db "$DB" --format csv | gzip -9n > results/reference/compare.csv.gz
# The committed summary.md sits beside report/, not in it: its figure links point into report/.
sed -e 's#](\([^)/]*\.svg\))#](report/\1)#g' \
    -e 's#Figures: SVG beside this file; the interactive version is index.html.#Figures: SVG in report/ and the interactive report/index.html (not committed: scripts/reference_report.sh writes them).#' \
    "$OUT/summary.md" > results/reference/summary.md
cp "$OUT/leaderboard.json" results/reference/
du -sh results/reference/summary.md results/reference/compare.csv.gz results/reference/leaderboard.json
echo "reference report: $OUT/index.html (not committed); committed: results/reference/{summary.md,compare.csv.gz,leaderboard.json}"
