#!/usr/bin/env bash
# The man page and the bash completion are installed with the package (issue 22):
#   installed_docs.sh BUILD_DIR EXE
# installs the docs component into a temporary prefix (a full `cmake --install` installs it too),
# checks the man page (every subcommand's section, the exit codes) and that the completion,
# sourced in bash, offers every subcommand of `areabench --help`, the members of `export` and
# the options of a subcommand.
set -uo pipefail
build="$1" exe="$2"
prefix="$(mktemp -d)"
trap 'rm -rf "$prefix"' EXIT
pass=0 fail=0
check() {  # check "what" command...
  local what="$1"; shift
  if "$@"; then pass=$((pass + 1)); echo "ok   $what"; else fail=$((fail + 1)); echo "FAIL $what"; fi
}
cmake --install "$build" --prefix "$prefix" --component docs >/dev/null || { echo "FAIL cmake --install"; exit 1; }
man="$prefix/share/man/man1/areabench.1"
comp="$prefix/share/bash-completion/completions/areabench"
check "man page installed ($man)" test -s "$man"
check "completion installed ($comp)" test -s "$comp"
subs=$("$exe" --help | sed -n '/^Subcommands:/,$p' | sed -n 's/^  \([a-z][a-z0-9-]*\).*/\1/p')
check "areabench --help lists subcommands" test -n "$subs"
check "--help lists the exit codes" bash -c "'$exe' --help | grep -q 'Exit codes: 0 success'"
check "a subcommand's --help lists the exit codes" bash -c "'$exe' sweep --help | grep -q 'Exit codes: 0 success'"
check "generate --help names its families, not itself" bash -c "! '$exe' generate --help | grep -q 'generate --help' && '$exe' generate --help | grep -q 'shelf'"
for s in $subs; do
  check "man page has a section for '$s'" grep -q "^\.SS \"areabench $s\"" "$man"
done
check "man page has 'export runs'" grep -q '^\.SS "areabench export runs"' "$man"
check "man page lists the exit codes" grep -q 'Exit codes' "$man"
# Completion: what bash would offer.
complete_words() {  # complete_words WORD... (the last one is being completed)
  bash -c 'source "$1"; shift; COMP_WORDS=("$@"); COMP_CWORD=$((${#COMP_WORDS[@]} - 1)); _areabench; printf "%s\n" "${COMPREPLY[@]}"' \
    _ "$comp" "$@"
}
offered=$(complete_words areabench "")
for s in $subs; do
  check "completion offers '$s'" grep -qx -- "$s" <<<"$offered"
done
check "completion of 'areabench ex' is export" test "$(complete_words areabench ex)" = export
check "completion offers 'export runs'" grep -qx runs <<<"$(complete_words areabench export "")"
check "completion offers run --retry-errors" grep -qx -- --retry-errors <<<"$(complete_words areabench run suite.json --re)"
check "completion offers export runs --format" grep -qx -- --format <<<"$(complete_words areabench export runs --fo)"
echo "installed_docs: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
