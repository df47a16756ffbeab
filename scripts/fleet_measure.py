#!/usr/bin/python3
"""Joint vs independent plans over the generated fleet families (issue 24; instances/fleet/README.md).

For every fleet file given, solves fleet_svp with the independent plans (a baseline spec) and a
joint spec, and prints per file the two reductions and their paired difference, then per spacing
class (closer than Ly / not) the mean difference, its standard error over the files and the
ratio mean/SE. Usage:

    /usr/bin/python3 scripts/fleet_measure.py [--bin build/cli/areabench] [--base independent]
        [--joint coordinate_descent] [--time-limit 60] FILE...
"""
import argparse
import json
import math
import re
import subprocess
import sys


def solve(binary, path, spec, time_limit):
    out = subprocess.run([binary, "solve", path, "--problem", "fleet_svp", "--solver", spec, "--json",
                          "--time-limit", str(time_limit)], capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit(f"{path} {spec}: exit {out.returncode}: {out.stderr.strip()}")
    j = json.loads(out.stdout)
    return j["objectives"]["fleet_svp_variance.reduction"]["value"], j["status"], j["wall_s"]


def summary(diffs):
    n = len(diffs)
    mean = sum(diffs) / n
    sd = math.sqrt(sum((d - mean) ** 2 for d in diffs) / (n - 1)) if n > 1 else float("nan")
    se = sd / math.sqrt(n) if n > 1 else float("nan")
    return n, mean, se


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", default="build/cli/areabench")
    ap.add_argument("--base", default="independent")
    ap.add_argument("--joint", default="coordinate_descent")
    ap.add_argument("--time-limit", type=float, default=60)
    ap.add_argument("files", nargs="+")
    a = ap.parse_args()
    rows = {"closer than Ly": [], "Ly or more": []}
    rel = {"closer than Ly": [], "Ly or more": []}
    print("file | spacing (Ly) | independent | joint (status, s) | joint - independent | relative")
    for f in a.files:
        sp = float(re.search(r"sp([0-9.]+)ly", f).group(1))
        b, _, _ = solve(a.bin, f, a.base, a.time_limit)
        j, st, w = solve(a.bin, f, a.joint, a.time_limit)
        key = "closer than Ly" if sp < 1 else "Ly or more"
        rows[key].append(j - b)
        rel[key].append((j - b) / b)
        print(f"{f} | {sp:g} | {b:.6e} | {j:.6e} ({st}, {w:.2f}) | {j - b:.4e} | {100 * (j - b) / b:.3f} %")
    for key, d in rows.items():
        if not d:
            continue
        n, mean, se = summary(d)
        _, rmean, rse = summary(rel[key])
        ratio = mean / se if se > 0 else float("inf")
        print(f"{key}: n = {n}, mean difference {mean:.4e} (m/s)^2*m^2 ± {se:.2e} (SE), {ratio:.1f} SE; "
              f"relative {100 * rmean:.3f} % ± {100 * rse:.3f} %")


if __name__ == "__main__":
    main()
