#!/usr/bin/python3
"""Cost of the Python evaluate against the C++ call, in one run (issue 20: at most 5 % more).

Python side: areabench.Problem.evaluate(x) on an svp_path path (argument conversion, the GIL
released, check + every svp_variance figure, the result dict). C++ side: the same process calls
Objective::evaluate (what the built-in solvers call) in a C++ loop
(areabench._areabench._time_cpp_evaluate). Blocks alternate between the two so that load from
other processes hits both alike; the ratio is that of the medians of the per-call block times.

    PYTHONPATH=build/python /usr/bin/python3 bench/python/bench_evaluate.py [--blocks 15] [--calls 50]
"""
import argparse
import json
import os
import statistics
import sys
import time

import numpy as np

import areabench
from areabench import _areabench

here = os.path.dirname(os.path.abspath(__file__))
ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
ap.add_argument("--instance", default=os.path.join(here, "..", "..", "instances", "mb06-b5.json"))
ap.add_argument("--path", default="5,80,5,80,5,80,5,80,5,80,5")
ap.add_argument("--blocks", type=int, default=15)
ap.add_argument("--calls", type=int, default=50, help="calls per block")
a = ap.parse_args()

prob = areabench.Problem(areabench.load_instance(a.instance), "svp_path")
x = np.array([float(v) for v in a.path.split(",")])
prob.evaluate(x)  # warm-up: the OA model's caches
_areabench._time_cpp_evaluate(prob._p, x, a.calls)
py_t, cpp_t = [], []
def python_block():
    t0 = time.perf_counter()
    for _ in range(a.calls):
        prob.evaluate(x)
    py_t.append((time.perf_counter() - t0) / a.calls)


def cpp_block():
    cpp_t.append(_areabench._time_cpp_evaluate(prob._p, x, a.calls) / a.calls)


for b in range(a.blocks):  # the order alternates: neither side always runs first
    for block in ((python_block, cpp_block) if b % 2 == 0 else (cpp_block, python_block)):
        block()
py_med, cpp_med = statistics.median(py_t), statistics.median(cpp_t)
out = {
    "instance": prob.instance.name,
    "path_m": x.tolist(),
    "blocks": a.blocks,
    "calls_per_block": a.calls,
    "python_evaluate_us": py_med * 1e6,
    "cpp_evaluate_us": cpp_med * 1e6,
    "ratio": py_med / cpp_med,
    "python_min_us": min(py_t) * 1e6,
    "cpp_min_us": min(cpp_t) * 1e6,
    "ratio_of_minima": min(py_t) / min(cpp_t),
}
json.dump(out, sys.stdout, indent=2)
print()
