#!/usr/bin/env bash
# Resume and retry by status (bench/runner/README.md, Resume; issue 22): a run whose plugin is
# missing is recorded env-error and run again by the next `run`; error rows are kept by a plain
# resume and run again by `run --retry-errors`; other statuses are final.
#   env_error_resume.sh EXE PLUGIN_DIR SOURCE_DIR
set -uo pipefail
exe="$(realpath "$1")" plugins="$(realpath "$2")" src="$(realpath "$3")"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
pass=0 fail=0
check() {
  local what="$1"; shift
  if "$@"; then pass=$((pass + 1)); echo "ok   $what"; else fail=$((fail + 1)); echo "FAIL $what"; fi
}
# A copy of the command outside the build tree finds no plugin (AREABENCH_PLUGIN_DIR unset).
mkdir -p "$work/bin"
cp "$exe" "$work/bin/areabench"
cat >"$work/suite.json" <<JSON
{"name": "env", "seed": 1, "repetitions": 2, "budget": {"time_s": 1},
 "instances": ["$src/instances/small.json"], "problems": ["svp_path"], "solvers": ["yoyo", "ga"]}
JSON
db="$work/r.sqlite"
status_counts() { sqlite3 "$db" "SELECT status || '=' || count(*) FROM runs GROUP BY status ORDER BY status" | tr '\n' ' '; }
(unset AREABENCH_PLUGIN_DIR; "$work/bin/areabench" run "$work/suite.json" --db "$db" >"$work/out1" 2>"$work/err1")
check "first run exits 0" test $? -eq 0
check "missing plugin recorded as env-error (got: $(status_counts))" test "$(status_counts)" = "env-error=2 feasible=1 "
check "run says the env-error runs will be retried" grep -q "they are retried" "$work/err1"
check "compare lists env-error runs" bash -c "'$exe' compare --db '$db' | grep -q 'env-error:2'"
(unset AREABENCH_PLUGIN_DIR; "$work/bin/areabench" run "$work/suite.json" --db "$db" >"$work/out2" 2>"$work/err2")
check "resume retries the env-error runs" grep -q "3 runs, 1 already in $db, 2 to do (retried: 2 env-error;" "$work/err2"
AREABENCH_PLUGIN_DIR="$plugins" "$work/bin/areabench" run "$work/suite.json" --db "$db" >"$work/out3" 2>"$work/err3"
check "with the plugin found they run (got: $(status_counts))" test "$(status_counts)" = "feasible=3 "
check "no duplicate rows" test "$(sqlite3 "$db" 'SELECT count(*) FROM runs')" -eq 3
check "objective values of the replaced rows only" test "$(sqlite3 "$db" 'SELECT count(DISTINCT run_id) FROM objective_values')" -eq 3
sqlite3 "$db" "UPDATE runs SET status = 'error', message = 'solver threw: test' WHERE id = (SELECT max(id) FROM runs)"
AREABENCH_PLUGIN_DIR="$plugins" "$work/bin/areabench" run "$work/suite.json" --db "$db" >"$work/out4" 2>"$work/err4"
check "plain resume keeps an error row" grep -q "3 runs, 3 already in $db, 0 to do" "$work/err4"
AREABENCH_PLUGIN_DIR="$plugins" "$work/bin/areabench" run "$work/suite.json" --db "$db" --retry-errors >"$work/out5" 2>"$work/err5"
check "--retry-errors runs it again" grep -q "2 already in $db, 1 to do (retried: 1 error;" "$work/err5"
check "and replaces it (got: $(status_counts))" test "$(status_counts)" = "feasible=3 "
AREABENCH_PLUGIN_DIR="$plugins" "$work/bin/areabench" run "$work/suite.json" --db "$db" --retry-errors >"$work/out6" 2>"$work/err6"
check "--retry-errors keeps feasible rows" grep -q "3 already in $db, 0 to do" "$work/err6"
check "compare after the retries: no env-error left" bash -c "! '$exe' compare --db '$db' | grep -q 'env-error'"
echo "env_error_resume: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
