#!/usr/bin/python3
"""A (1+1)-evolution strategy with the 1/5 success rule, speaking areabench's ask-tell pipe
protocol (docs/protocol/README.md) on stdin/stdout. Plain Python 3 and numpy, no areabench import:
  areabench solve instances/small.json --max-evals 300 --external "/usr/bin/python3 examples/pipe/one_plus_one_es.py"
"""
import json, sys
import numpy as np

def ask(message):  # one request, one reply
    print(json.dumps(message), flush=True)
    return json.loads(sys.stdin.readline())

problem = json.loads(sys.stdin.readline())
assert problem["protocol"] == "areabench-ask-tell" and problem["version"] == 1, problem
rng = np.random.default_rng(problem["seed"])
sign = 1.0 if problem["sense"] == "max" else -1.0
if "path" in problem:  # depths z0..zN in metres; z0 is fixed (lower = upper)
    lo, hi = np.array(problem["path"]["lower_m"]), np.array(problem["path"]["upper_m"])
    x, integer = lo.copy(), np.zeros(len(lo), bool)  # the shallowest path: feasible
else:  # parameter problems: one value per variable, integers where the variable says so
    V = problem["params"]["variables"]
    lo = np.array([v["lower"] for v in V], float)
    hi = np.array([v["upper"] if v["upper"] is not None else 10 * v["lower"] + 10 for v in V], float)
    x, integer = np.array(problem["params"]["default"], float), np.array([v["integer"] for v in V])
sigma = 0.2 * (hi - lo)
reply = ask({"evaluate": x.tolist()})
best, f_best = x, reply["value"] if reply.get("feasible") else -sign * np.inf
while reply["type"] == "value" and not reply["budget_exhausted"]:
    y = np.clip(best + sigma * rng.standard_normal(len(best)), lo, hi)
    y = np.where(integer, np.round(y), y)
    reply = ask({"evaluate": y.tolist()})
    if reply["type"] == "value" and reply["feasible"] and sign * reply["value"] > sign * f_best:
        best, f_best, sigma = y, reply["value"], sigma * 1.5
    else:
        sigma = sigma * 0.9
result = ask({"final": best.tolist()})
print("(1+1)-ES:", result["status"], result["value"], file=sys.stderr)
