#!/usr/bin/python3
"""areabench's PE beside RAM 1.5 on the same ram.in (issue 25.5): whole-process time, paired runs,
and the accuracy of tl.line.

    bench/pe/ram_compare.py [--areabench PATH] [--ram PATH] [--pairs N] [--json] [RAM_IN ...]

Default inputs: RAM's own test problem (tests/pe/data/ram.in, 50 Hz, 50 km), a 100-Hz shelf case
and a 400-Hz fine-grid case (bench/pe/cases/). RAM is the gfortran -O2 build of
../shared/reference/ram1.5/build.sh (default /tmp/ram/ram; build it first). Each pair runs both
processes on the input in a scratch folder, in alternating order, RAM as `ram ./ ram.in tl.grid
tl.line` (it writes both files, as its users run it), areabench as `areabench tl --ram-in ram.in
--line tl.line`. Reported per input: the median wall time of each, the median of the per-pair
ratios areabench / RAM, and mean / max |ΔTL| (dB) over the ranges of tl.line. Exit 1 when an
output is missing or the ranges differ.
"""
import argparse
import json
import math
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.normpath(os.path.join(HERE, "..", ".."))
DEFAULT_INPUTS = [os.path.join(SOURCE, "tests", "pe", "data", "ram.in"),
                  os.path.join(HERE, "cases", "shelf-100hz.in"),
                  os.path.join(HERE, "cases", "fine-400hz.in")]


def read_line(path):
    """tl.line: (range m, TL dB) rows."""
    rows = []
    with open(path) as f:
        for n, line in enumerate(f, 1):
            parts = line.split()
            if not parts:
                continue
            if len(parts) < 2:
                raise ValueError(f"{path}:{n}: expected 'range TL', got {line.strip()!r}")
            rows.append((float(parts[0]), float(parts[1])))
    return rows


def timed(cmd, cwd):
    t0 = time.perf_counter()
    r = subprocess.run(cmd, cwd=cwd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    dt = time.perf_counter() - t0
    if r.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} (in {cwd}) exited {r.returncode}: {r.stderr.strip()[:400]}")
    return dt


def compare(ram_in, areabench, ram, pairs):
    work = tempfile.mkdtemp(prefix="ram-compare-")
    try:
        rdir, adir = os.path.join(work, "ram"), os.path.join(work, "areabench")
        for d in (rdir, adir):
            os.mkdir(d)
            shutil.copy(ram_in, os.path.join(d, "ram.in"))
        run_ram = lambda: timed([ram, "./", "ram.in", "tl.grid", "tl.line"], rdir)
        run_ab = lambda: timed([areabench, "tl", "--ram-in", "ram.in", "--line", "tl.line"], adir)
        run_ram(), run_ab()  # warm the page cache; not counted
        t_ram, t_ab, ratio = [], [], []
        for k in range(pairs):
            if k % 2 == 0:
                a, b = run_ab(), run_ram()
            else:
                b, a = run_ram(), run_ab()
            t_ab.append(a)
            t_ram.append(b)
            ratio.append(a / b)
        lr, la = read_line(os.path.join(rdir, "tl.line")), read_line(os.path.join(adir, "tl.line"))
        if len(lr) != len(la) or any(abs(x[0] - y[0]) > 1e-3 for x, y in zip(lr, la)):
            raise RuntimeError(f"{ram_in}: tl.line ranges differ (RAM {len(lr)} rows, areabench {len(la)} rows)")
        d = [abs(x[1] - y[1]) for x, y in zip(lr, la) if math.isfinite(x[1]) and math.isfinite(y[1])]
        return {"input": os.path.relpath(ram_in, SOURCE) if ram_in.startswith(SOURCE) else ram_in,
                "pairs": pairs, "ram_s": statistics.median(t_ram), "areabench_s": statistics.median(t_ab),
                "ratio": statistics.median(ratio), "ratio_min": min(ratio), "ratio_max": max(ratio),
                "ranges": len(lr), "mean_abs_dtl_db": sum(d) / len(d) if d else float("nan"),
                "max_abs_dtl_db": max(d) if d else float("nan")}
    finally:
        shutil.rmtree(work, ignore_errors=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("inputs", nargs="*", help="ram.in files (default: RAM's test problem and bench/pe/cases/*.in)")
    ap.add_argument("--areabench", default=os.path.join(SOURCE, "build", "cli", "areabench"))
    ap.add_argument("--ram", default="/tmp/ram/ram", help="RAM 1.5 binary (../shared/reference/ram1.5/build.sh OUT)")
    ap.add_argument("--pairs", type=int, default=9, help="paired runs per input (default 9)")
    ap.add_argument("--json", action="store_true", help="one JSON object instead of the table")
    a = ap.parse_args()
    for exe, what in ((a.areabench, "areabench"), (a.ram, "RAM 1.5")):
        if not (os.path.isfile(exe) and os.access(exe, os.X_OK)):
            print(f"ram_compare.py: {exe}: no {what} executable", file=sys.stderr)
            return 2
    if a.pairs < 1:
        print("ram_compare.py: --pairs: expected >= 1", file=sys.stderr)
        return 2
    with open("/proc/loadavg") as f:
        load_before = " ".join(f.read().split()[:3])
    try:
        rows = [compare(os.path.abspath(p), a.areabench, a.ram, a.pairs) for p in (a.inputs or DEFAULT_INPUTS)]
    except (RuntimeError, ValueError, OSError) as e:
        print(f"ram_compare.py: {e}", file=sys.stderr)
        return 1
    with open("/proc/loadavg") as f:
        load_after = " ".join(f.read().split()[:3])
    if a.json:
        print(json.dumps({"load_average": [load_before, load_after], "inputs": rows}, indent=1))
        return 0
    print(f"{'input':<34} {'RAM s':>8} {'areabench s':>12} {'ratio':>7} {'(min-max)':>13} {'mean|dTL|':>10} {'max|dTL|':>9}")
    for r in rows:
        print(f"{r['input']:<34} {r['ram_s']:8.4f} {r['areabench_s']:12.4f} {r['ratio']:7.3f} "
              f"{r['ratio_min']:6.2f}-{r['ratio_max']:<6.2f} {r['mean_abs_dtl_db']:10.2e} {r['max_abs_dtl_db']:9.2e}")
    print(f"median of {a.pairs} paired runs each; load average {load_before} before, {load_after} after")
    return 0


if __name__ == "__main__":
    sys.exit(main())
