#!/usr/bin/python3
"""Progress of long commands on a terminal (issue 22): with stderr on a pseudo-terminal, `sweep`,
`solve` and `run` show progress on stderr (a redrawn bar: carriage return and ESC[K); with
TERM=dumb plain lines without any escape code or carriage return; with stderr on a pipe nothing
(run: one line per finished run, no escape code). stdout is a pipe throughout and never carries
progress.

    progress_tty.py --exe build/cli/areabench --source SRC
"""
import argparse
import os
import re
import select
import subprocess
import sys
import tempfile
import termios

failures, passed = [], []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what, flush=True)
    (passed if cond else failures).append(what)


def run_tty(cmd, cwd, term):
    """Runs cmd with stderr on a pty (no output post-processing, so the bytes are the program's);
    returns (exit code, stdout bytes, stderr bytes)."""
    master, slave = os.openpty()
    attrs = termios.tcgetattr(slave)
    attrs[1] &= ~termios.OPOST  # no \n -> \r\n translation: a \r seen is the program's
    termios.tcsetattr(slave, termios.TCSANOW, attrs)
    env = dict(os.environ)
    env.pop("AREABENCH_PROGRESS", None)
    env["TERM"] = term
    with tempfile.TemporaryFile() as out:
        p = subprocess.Popen(cmd, cwd=cwd, env=env, stdin=subprocess.DEVNULL, stdout=out, stderr=slave)
        os.close(slave)
        err = b""
        while True:
            r, _, _ = select.select([master], [], [], 1.0)
            if master in r:
                try:
                    chunk = os.read(master, 65536)
                except OSError:  # EIO: every slave end closed
                    break
                if not chunk:
                    break
                err += chunk
            elif p.poll() is not None:
                break
        rc = p.wait(timeout=120)
        os.close(master)
        out.seek(0)
        return rc, out.read(), err


def run_pipe(cmd, cwd):
    env = dict(os.environ)
    env.pop("AREABENCH_PROGRESS", None)
    env["TERM"] = "xterm"
    p = subprocess.run(cmd, cwd=cwd, env=env, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                       timeout=120)
    return p.returncode, p.stdout, p.stderr


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--exe", required=True)
    ap.add_argument("--source", required=True)
    a = ap.parse_args()
    exe, src = os.path.abspath(a.exe), os.path.abspath(a.source)
    small = os.path.join(src, "instances", "small.json")
    fig = os.path.join(src, "instances", "fig7-10.json")
    with tempfile.TemporaryDirectory() as tmp:
        sweep = [exe, "sweep", small, fig, "--time-limit", "0.4"]
        rc, out, err = run_tty(sweep, tmp, "xterm")
        check(rc == 0, f"sweep on a terminal exits 0 (got {rc})")
        # Nothing is drawn in the first second (StatusLine's delay): small.json alone may finish
        # within it on a quiet machine, so the check reads the second instance's line.
        check(b"sweep: instance 2/2 fig7-10" in err,
              "sweep on a terminal names each instance on stderr")
        check(b"\r" in err and b"\x1b[K" in err, "sweep on a terminal redraws one line (CR + ESC[K)")
        check(b"solver" in err and b"(0m0" in err, "the bar names the solver and the elapsed time")
        check(b"sweep: instance" not in out and b"\x1b" not in out, "stdout carries no progress")
        check(b"of graph best" in out, "the sweep table has the 'of graph best' column")

        rc, out, err = run_tty(sweep, tmp, "dumb")
        check(rc == 0, f"sweep with TERM=dumb exits 0 (got {rc})")
        check(b"sweep: instance " in err and b"\n" in err, "TERM=dumb: progress as plain lines")
        check(b"\x1b" not in err and b"\r" not in err, "TERM=dumb: no escape code, no carriage return")

        rc, out, err = run_pipe(sweep, tmp)
        check(rc == 0, f"sweep into pipes exits 0 (got {rc})")
        check(b"sweep: instance" not in err and b"\x1b" not in err, "sweep into a pipe: no progress on stderr")

        solve = [exe, "solve", os.path.join(src, "instances", "mb06-b5.json"), "--solver", "ga", "--time-limit", "2.5"]
        rc, out, err = run_tty(solve, tmp, "xterm")
        check(rc == 0, f"solve ga on a terminal exits 0 (got {rc})")
        check(b"solve ga on mb06-b5: solving" in err and b"evaluations" in err,
              "solve on a terminal shows the solver's evaluations")
        check(err.endswith(b"\r\x1b[K"), "solve erases its bar before the result")
        rc, out, err = run_pipe(solve, tmp)
        check(b"solving" not in err, "solve into a pipe: no progress")

        suite = os.path.join(tmp, "suite.json")
        with open(suite, "w") as f:
            f.write('{"name": "tty", "seed": 1, "budget": {"time_s": 1}, "instances": ["%s"], '
                    '"problems": ["svp_path"], "solvers": ["yoyo", "greedy", "local", "ga"]}' % small)
        rc, out, err = run_tty([exe, "run", suite, "--db", os.path.join(tmp, "a.sqlite")], tmp, "dumb")
        check(rc == 0, f"run with TERM=dumb exits 0 (got {rc})")
        check(re.search(rb"\[ *1/\d+\] small svp_path yoyo #0: feasible", err) is not None and b"\x1b" not in err and
              b"\r" not in err,
              "run with TERM=dumb: one plain line per run, no escape code")
        rc, out, err = run_tty([exe, "run", suite, "--db", os.path.join(tmp, "b.sqlite")], tmp, "xterm")
        check(rc == 0 and b"\x1b[K" in err and b"[####" in err, "run on a terminal draws its bar")
    print(f"progress_tty: {len(passed)} passed, {len(failures)} failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
