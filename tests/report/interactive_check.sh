#!/usr/bin/env bash
# Usage: interactive_check.sh AREABENCH INSTANCES_DIR WORK_DIR NODE_MODULES
# Runs a small suite (both path problems, four solvers; and a cheap yoyo_params grid), writes the report and checks the
# interactive page in headless Chromium with puppeteer-core (interactive_check.js): no console
# error, no network request, one leaderboard row per (instance, problem) of `compare --format
# json`, sorting, filtering, a chart's hover value, a first screen that is not blank; and the
# report folder under 10 MB.
set -euo pipefail
cli=$1 instances=$2 work=$3 modules=$4
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
node=$(command -v node || true)
[ -n "$node" ] || { echo "node not found: apt-get install nodejs (scripts/setup.sh installs it)" >&2; exit 1; }
[ -d "$modules/puppeteer-core" ] || { echo "puppeteer-core not found in $modules (cmake configure runs npm ci there)" >&2; exit 1; }
rm -rf "$work" && mkdir -p "$work"
cat > "$work/suite.json" << JSON
{"name": "interactive-check", "seed": 5, "repetitions": 3, "budget": {"time_s": 4},
 "instances": ["$instances/fig7-10.json", "$instances/small.json"],
 "problems": ["svp_path", "linear_tl_path"],
 "solvers": [{"spec": "exhaustive", "repetitions": 1}, "yoyo", "greedy", "lookback", "local"]}
JSON
"$cli" run "$work/suite.json" --db "$work/db.sqlite" --jobs 2 > "$work/run.log" 2>&1 || { cat "$work/run.log"; exit 1; }
# The yoyo_params section (grid heat map and tracks, from the runs' typed study): a cheap grid (~1 s).
cat > "$work/yoyo.json" << JSON
{"name": "interactive-check-yoyo", "seed": 5, "repetitions": 1, "budget": {"time_s": 20},
 "instances": ["$instances/mb06-b5.json"], "problems": ["yoyo_params:evaluator=svp,truths=3"],
 "solvers": ["grid", "nlopt_gamma"]}
JSON
"$cli" run "$work/yoyo.json" --db "$work/db.sqlite" --jobs 2 >> "$work/run.log" 2>&1 || { cat "$work/run.log"; exit 1; }
"$cli" report --db "$work/db.sqlite" --out "$work/report" > "$work/report.log" 2>&1 || { cat "$work/report.log"; exit 1; }
"$cli" compare --db "$work/db.sqlite" --format json > "$work/compare.json"
rows=$(/usr/bin/python3 -c 'import json,sys; print(len(json.load(open(sys.argv[1]))["groups"]))' "$work/compare.json")
size_kb=$(du -sk "$work/report" | cut -f1)
echo "report folder: ${size_kb} kB"
if [ "$size_kb" -gt 10240 ]; then echo "the report folder is ${size_kb} kB, over 10 MB" >&2; exit 1; fi
AREABENCH_EXPECT_SECTION_CHARTS=cd,plane NODE_PATH="$modules" "$node" "$here/interactive_check.js" "$work/report" "$rows" "$work/first-screen.png"
