#!/usr/bin/env bash
# Lists the project's longest C++ functions (Universal Ctags: start and end line of every function
# definition), longest first: `scripts/longest_functions.sh [N]` (default 15). Tests, examples and
# third-party code are left out. Issue 23 asks for none over about 150 lines.
set -euo pipefail
cd "$(dirname "$0")/.."
n="${1:-15}"
git ls-files -- '*.cpp' '*.hpp' ':!tests/' ':!examples/' |
  ctags -L - --languages=C++ --kinds-C++=f --fields=+ne --extras=-F -x --_xformat='%{end} %{line} %{input} %{name}' |
  awk '$1 != "" && $2 != "" { printf "%5d  %s:%d  %s\n", $1 - $2 + 1, $3, $2, $4 }' | sort -rn | head -n "$n"
