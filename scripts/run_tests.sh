#!/usr/bin/env bash
# Command 2 of the README: set up (install, configure, build) and run the whole test suite.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$here/scripts/setup.sh"
build="${AREABENCH_BUILD_DIR:-$here/build}"
ctest --test-dir "$build" --output-on-failure -j "${AREABENCH_JOBS:-$(nproc)}" --timeout 900 "$@"
