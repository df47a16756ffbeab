#!/usr/bin/env bash
# clang-tidy-14 with the agreed checks (.clang-tidy: bugprone-*, performance-*; warnings are
# errors) on the sources of the folders that pass them; exit 1 on any warning.
#   scripts/check_tidy.sh [BUILD_DIR]   (default build/, which holds compile_commands.json)
# Run by ctest as style.clang_tidy. A folder joins the list in the commit that makes it pass.
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-build}"
folders=(core protocol)
tidy="${CLANG_TIDY:-clang-tidy-14}"
if ! command -v "$tidy" > /dev/null; then
  echo "check_tidy: $tidy not found (Debian package clang-tidy-14; scripts/setup.sh installs it)" >&2
  exit 2
fi
if [[ ! -f "$build/compile_commands.json" ]]; then
  echo "check_tidy: $build/compile_commands.json missing (configure the build first)" >&2
  exit 2
fi
mapfile -t files < <(git ls-files -- "${folders[@]}" | grep -E '\.cpp$')
status=0
for f in "${files[@]}"; do
  "$tidy" -p "$build" --quiet "$f" 2> /dev/null || status=1
done
if ((status)); then
  echo "check_tidy: warnings above (checks in .clang-tidy)" >&2
  exit 1
fi
echo "check_tidy: ${#files[@]} files in ${folders[*]} pass .clang-tidy"
