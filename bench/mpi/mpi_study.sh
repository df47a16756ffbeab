#!/usr/bin/env bash
# One Monte-Carlo study on 1 rank and on K ranks (`run --distribute truths`, issue 25.4): checks
# that every recorded figure is the same and reports the throughput ratio (wall of the 1-rank run
# over the wall of the K-rank run), the CPU-bound ratio (CPU seconds of the 1-rank process over
# those of the busiest rank: the wall ratio on K idle cores; it does not depend on the load) and
# the load average before and after.
#
#   bench/mpi/mpi_study.sh [--np K] [--areabench PATH] [SUITE...]
#
# Default: K = 2, build/cli/areabench, the three suites of bench/mpi/. MPIRUN overrides the
# launcher (default: mpirun --oversubscribe --allow-run-as-root; OpenMPI refuses root without
# the second flag and more ranks than cores without the first). Exit status 1 when a figure
# differs between the two runs.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
np=2
areabench=${AREABENCH:-$here/../../build/cli/areabench}
suites=()
while [ $# -gt 0 ]; do
  case "$1" in
    --np) np=$2; shift 2 ;;
    --areabench) areabench=$2; shift 2 ;;
    -h|--help) sed -n '2,13p' "$0"; exit 0 ;;
    *) suites+=("$1"); shift ;;
  esac
done
[ ${#suites[@]} -gt 0 ] || suites=("$here/study-yoyo-mc.json" "$here/study-routing.json" "$here/study-mc-tl.json")
[ -x "$areabench" ] || { echo "mpi_study.sh: $areabench: no areabench executable (build it or pass --areabench)" >&2; exit 2; }
command -v sqlite3 > /dev/null || { echo "mpi_study.sh: sqlite3 (the command) is needed" >&2; exit 2; }
[ -x /usr/bin/time ] || { echo "mpi_study.sh: /usr/bin/time is needed (apt-get install time)" >&2; exit 2; }
read -r -a mpirun <<< "${MPIRUN:-mpirun --oversubscribe --allow-run-as-root}"
command -v "${mpirun[0]}" > /dev/null || { echo "mpi_study.sh: ${mpirun[0]} not found (apt-get install openmpi-bin)" >&2; exit 2; }

# Every figure that is a result (not a timing) of every run, one line each.
figures() {
  sqlite3 "$1" "SELECT run_key || ' ' || status || ' ' || coalesce(printf('%!.17g', objective_value), 'NULL') || ' ' ||
                       coalesce(params_json, '') || ' ' || coalesce(path_json, '') || ' ' || evaluations FROM runs ORDER BY run_key;
                SELECT r.run_key || ' ' || o.objective || ' ' || coalesce(printf('%!.17g', o.value), 'NULL')
                  FROM objective_values o JOIN runs r ON r.id = o.run_id ORDER BY r.run_key, o.objective;"
}
now() { date +%s.%N; }
load() { cut -d' ' -f1-3 /proc/loadavg; }

status=0
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
printf '%-18s %5s %9s %9s %7s %9s %9s %8s %9s  %s\n' suite ranks "1-rank s" "K-rank s" ratio "1-rank cpu" "max cpu" "cpu ratio" identical \
  "load average (before / after)"
for suite in "${suites[@]}"; do
  name=$(basename "$suite" .json)
  before=$(load)
  t0=$(now)
  /usr/bin/time -f "%U %S" -o "$tmp/$name-cpu1" "$areabench" run "$suite" --db "$tmp/$name-1.sqlite" --no-progress-bar \
    > "$tmp/$name-1.log" 2>&1 ||
    { echo "mpi_study.sh: the 1-rank run of $suite failed:" >&2; cat "$tmp/$name-1.log" >&2; exit 1; }
  t1=$(now)
  # Each rank under /usr/bin/time, its CPU seconds in $tmp/$name-cpuK.RANK.
  "${mpirun[@]}" -np "$np" sh -c 'exec /usr/bin/time -f "%U %S" -o "$0.${OMPI_COMM_WORLD_RANK:-${PMI_RANK:-${PMIX_RANK:-0}}}" "$@"' \
    "$tmp/$name-cpuK" "$areabench" run "$suite" --db "$tmp/$name-$np.sqlite" --distribute truths --no-progress-bar \
    > "$tmp/$name-$np.log" 2>&1 ||
    { echo "mpi_study.sh: the $np-rank run of $suite failed:" >&2; cat "$tmp/$name-$np.log" >&2; exit 1; }
  t2=$(now)
  after=$(load)
  if diff <(figures "$tmp/$name-1.sqlite") <(figures "$tmp/$name-$np.sqlite") > "$tmp/$name.diff"; then same=yes; else same=NO; status=1; fi
  cpu1=$(awk '{ print $1 + $2 }' "$tmp/$name-cpu1")
  cpuk=$(cat "$tmp/$name-cpuK".* | awk '{ c = $1 + $2; if (c > m) m = c } END { print m }')
  awk -v n="$name" -v k="$np" -v a="$t0" -v b="$t1" -v c="$t2" -v s="$same" -v l1="$before" -v l2="$after" \
    -v u="$cpu1" -v m="$cpuk" \
    'BEGIN { printf "%-18s %5d %9.2f %9.2f %6.2fx %9.2f %9.2f %7.2fx %9s  %s / %s\n", n, k, b - a, c - b, (b - a) / (c - b),
             u, m, u / m, s, l1, l2 }'
  grep -h "Monte-Carlo loops over" "$tmp/$name-$np.log" | sed 's/^run [^ ]*: /    /' || true
  [ "$same" = yes ] || { echo "    figures differ:"; head -20 "$tmp/$name.diff"; }
done
exit $status
