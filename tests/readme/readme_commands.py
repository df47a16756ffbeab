#!/usr/bin/python3
"""Runs every command of the README code blocks against a build (issue 22: every README command
is executed by a test).

    readme_commands.py --source SRC --build BUILD [--readme README.md ...] [--list]

Each ```sh block of each README is read (a line ending in a backslash continues on the next);
every line that is neither empty nor a comment is a command. `B=build/cli/areabench` sets $B; the
other commands run one by one, in order, with bash, in a scratch copy of the source tree (build/
is a link to BUILD, results/ starts empty), so what a command writes never reaches the checkout.
A command fails on an exit code other than 0 (or the code a `# exit N` comment on its line
documents). Two kinds of change are made, both listed in the output:
  - SUBSTITUTIONS below: /tmp/ becomes the scratch dir's tmp/, and a few commands that take
    minutes get a reduced budget (each rule says why);
  - SKIPS below: commands not run at all, with the reason.
A command that no rule covers runs as written. Ends with 'N passed, N failed'.
"""
import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

def _spec_with(keys):
    """A replacement for NAME[:k=v,...] that sets `keys` and keeps the other parameters."""
    def rep(m):
        params = [kv for kv in (m.group(2) or "").lstrip(":").split(",") if kv]
        kept = [kv for kv in params if kv.split("=")[0] not in keys]
        return m.group(1) + ":" + ",".join(kept + [f"{k}={v}" for k, v in keys.items()])
    return rep


# (regex, replacement, why): applied in order to every command; a replacement is a string
# ({scratch}: the scratch dir) or a function of the match.
SUBSTITUTIONS = [
    (r"(?<![\w.])/tmp/", "{scratch}/tmp/", "outputs in the scratch dir, not the shared /tmp"),
    (r"^areabench ", "$B ", "outputs in the scratch dir: a bare `areabench` is this build's command"),
    (r"--prefix /opt/areabench", "--prefix {scratch}/opt/areabench", "install into the scratch dir"),
    (r"^(\$B sweep instances/\*\.json)(?!.*--time-limit)", r"\1 --time-limit 0.2",
     "sweep: 0.2 s per run instead of the default 60 s (7 instances x every solver)"),
    (r"(--problem adaptive_routing)(:[^\s]*)?(?=\s)", _spec_with({"test_truths": 2, "realizations": 2}),
     "adaptive_routing: 2 test truths x 2 realizations (the README's: up to 160 x 20, minutes)"),
    (r"(--solver (?:kernel_q|knn))(:[^\s]*)?(?=\s)", _spec_with({"T_train": 4}),
     "kernel_q / knn: 4 training truths (default 100)"),
    (r"(--problem yoyo_params)(:evaluator=mc[^\s]*)(?=\s)", _spec_with({"truths": 2, "realizations": 4}),
     "yoyo_params mc: 2 truths x 4 realizations"),
]

# (regex, why): commands not run.
SKIPS = [
    (r"^\./scripts/run_main\.sh", "the main job itself (about 4 minutes of benchmarking into results/; too long for the test suite)"),
    (r"^\./scripts/run_tests\.sh", "the test suite itself (this test is part of it)"),
    (r"run instances/suites/routing-regimes(-best)?\.json", "a routing suite of minutes (408 s CPU on one core): "
     "its problem and solvers run in the `solve` lines with reduced budgets"),
    (r"report --db regimes\.sqlite", "reads the database of the skipped routing-regimes suite run"),
]


def blocks(text):
    """Command lines of the ```sh / ```bash / ``` blocks of a Markdown text."""
    out, inside, lang, buf = [], False, "", ""
    for line in text.splitlines():
        m = re.match(r"^\s*```(\w*)\s*$", line)
        if m:
            if not inside:
                inside, lang = True, m.group(1)
            else:
                inside = False
            continue
        if not inside or lang not in ("sh", "bash", "shell", ""):
            continue
        if buf:
            buf += "\n" + line
        else:
            buf = line
        if buf.endswith("\\"):
            continue
        cmd, buf = buf.strip(), ""
        if cmd and not cmd.startswith("#"):
            out.append(cmd)
    return out


def expected_exit(cmd):
    m = re.search(r"#\s*exit (\d+)\s*$", cmd)
    return int(m.group(1)) if m else 0


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--source", required=True)
    ap.add_argument("--build", required=True)
    ap.add_argument("--readme", action="append")
    ap.add_argument("--timeout", type=float, default=240, help="seconds per command")
    ap.add_argument("--list", action="store_true", help="print the commands as they would run, run nothing")
    a = ap.parse_args()
    src, build = os.path.abspath(a.source), os.path.abspath(a.build)
    readmes = a.readme or ["README.md"]

    scratch = tempfile.mkdtemp(prefix="areabench-readme-")
    ok = failed = 0
    skipped, substituted = [], []
    try:
        def ignore(d, names):  # the checkout's .git, results/ and build folders
            top = os.path.abspath(d) == src
            return [n for n in names if (top and (n in (".git", "results") or n.startswith("build"))) or
                    os.path.join(os.path.abspath(d), n) == build]
        work = os.path.join(scratch, "tree")
        shutil.copytree(src, work, ignore=ignore, symlinks=True)
        os.makedirs(os.path.join(work, "results"))
        os.symlink(build, os.path.join(work, "build"))
        os.makedirs(os.path.join(scratch, "tmp"))
        env = dict(os.environ)
        env["AREABENCH_DB"] = os.path.join(scratch, "tmp", "default.sqlite")
        env.setdefault("AREABENCH_CACHE_DIR", os.path.join(scratch, "cache"))
        env["AREABENCH_PROGRESS"] = "off"
        B = None
        for readme in readmes:
            with open(os.path.join(src, readme), encoding="utf-8") as f:
                cmds = blocks(f.read())
            print(f"== {readme}: {len(cmds)} commands", flush=True)
            for cmd in cmds:
                m = re.match(r"^B=(\S+)\s*$", cmd)
                if m:
                    B = m.group(1)
                    if not os.path.exists(os.path.join(work, B)):
                        print(f"FAIL: {cmd}: {B} does not exist in the build", flush=True)
                        failed += 1
                    else:
                        ok += 1
                    continue
                skip = next((why for rx, why in SKIPS if re.search(rx, cmd)), None)
                if skip:
                    skipped.append((readme, cmd, skip))
                    print(f"SKIP ({skip}): {cmd}", flush=True)
                    continue
                run, whys = cmd, []
                for rx, rep, why in SUBSTITUTIONS:
                    new = re.sub(rx, rep.replace("{scratch}", scratch) if isinstance(rep, str) else rep, run, flags=re.M)
                    if new != run and not why.startswith("outputs in the scratch"):
                        whys.append(why)
                    run = new
                if whys:
                    substituted.append((readme, cmd, run, whys))
                if a.list:
                    print(run)
                    continue
                if "$B" in run and not B:
                    print(f"FAIL: {cmd}: $B used before B= is set", flush=True)
                    failed += 1
                    continue
                env["B"] = B or ""
                want = expected_exit(cmd)
                t0 = time.monotonic()
                try:
                    p = subprocess.run(["bash", "-o", "pipefail", "-c", run], cwd=work, env=env, stdin=subprocess.DEVNULL,
                                       stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=a.timeout)
                    rc, out, err = p.returncode, p.stdout, p.stderr
                except subprocess.TimeoutExpired as e:
                    rc, out, err = "timeout", e.stdout or b"", e.stderr or b""
                dt = time.monotonic() - t0
                note = f" [reduced: {'; '.join(whys)}]" if whys else ""
                if rc == want:
                    ok += 1
                    print(f"ok ({dt:.1f} s): {cmd}{note}", flush=True)
                else:
                    failed += 1
                    print(f"FAIL (exit {rc}, expected {want}, {dt:.1f} s): {cmd}\n  ran: {run}", flush=True)
                    for name, text in (("stdout", out), ("stderr", err)):
                        t = text.decode(errors="replace").strip()
                        if t:
                            print(f"  {name} (last lines):\n    " + "\n    ".join(t.splitlines()[-15:]), flush=True)
    finally:
        shutil.rmtree(scratch, ignore_errors=True)
    print("\nsubstitutions (reduced budgets):")
    for readme, cmd, run, whys in substituted:
        print(f"  {readme}: {cmd}\n    -> {run}\n    because: {'; '.join(whys)}")
    print("skipped:")
    for readme, cmd, why in skipped:
        print(f"  {readme}: {cmd}: {why}")
    if a.list:
        return 0
    print(f"readme: {ok} passed, {failed} failed")
    return 0 if failed == 0 and ok > 0 else 1


if __name__ == "__main__":
    sys.exit(main())
