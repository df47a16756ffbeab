#!/usr/bin/env bash
# Command 1 of the README: set up (install, configure, build) and run the main job: every
# registered solver that fits, on the bundled instances, with a comparison table.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$here/scripts/setup.sh"
build="${AREABENCH_BUILD_DIR:-$here/build}"
cd "$here"
"$build/cli/areabench" sweep instances/fig7-10.json instances/small.json instances/mb06-b5.json \
  instances/mb06-b5-lr400.json instances/deep-shelf.json --time-limit "${AREABENCH_TIME_LIMIT:-60}"
