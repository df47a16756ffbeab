#!/usr/bin/env bash
# Command 1 of the README: set up (install, configure, build), then the main job: the default
# benchmark suite (every registered solver that fits, on every bundled instance, both path
# problems) into the results database, the comparison table, and the HTML report.
#   AREABENCH_DB      results database (default results/areabench.sqlite; re-running resumes)
#   AREABENCH_REPORT  report directory (default results/report)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$here/scripts/setup.sh"
build="${AREABENCH_BUILD_DIR:-$here/build}"
db="${AREABENCH_DB:-$here/results/areabench.sqlite}"
report="${AREABENCH_REPORT:-$here/results/report}"
cd "$here"
"$build/cli/areabench" run instances/suites/default.json --db "$db"
"$build/cli/areabench" compare --db "$db" --format md
"$build/cli/areabench" report --db "$db" --out "$report"
echo "report: $report/index.html"
