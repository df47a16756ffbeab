#!/usr/bin/env bash
# Checks (default) or applies (--fix) the C++ style of .clang-format with Debian's clang-format-14
# on the folders that follow it; exit 1 listing each file that would change. Run by ctest as
# style.clang_format. A folder joins the list in the commit that formats it (scripts/check_format.sh --fix).
set -euo pipefail
cd "$(dirname "$0")/.."
folders=(core protocol objectives/pe python/src)
fmt="${CLANG_FORMAT:-clang-format-14}"
if ! command -v "$fmt" > /dev/null; then
  echo "check_format: $fmt not found (Debian package clang-format-14; scripts/setup.sh installs it)" >&2
  exit 2
fi
mapfile -t files < <(git ls-files -- "${folders[@]}" | grep -E '\.(cpp|hpp|h|cc)$')
if [[ "${1:-}" == "--fix" ]]; then
  "$fmt" -i "${files[@]}"
  exit 0
fi
bad=()
for f in "${files[@]}"; do
  "$fmt" --dry-run -Werror "$f" > /dev/null 2>&1 || bad+=("$f")
done
if ((${#bad[@]})); then
  echo "check_format: ${#bad[@]} file(s) differ from .clang-format (fix: scripts/check_format.sh --fix):" >&2
  printf '  %s\n' "${bad[@]}" >&2
  exit 1
fi
echo "check_format: ${#files[@]} files in ${folders[*]} follow .clang-format"
