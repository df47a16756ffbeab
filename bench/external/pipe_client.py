#!/usr/bin/python3
"""The Python twin of pipe_client.cpp: K evaluations of the shallowest path, then final."""
import json, sys
k = int(sys.argv[1])
problem = json.loads(sys.stdin.readline())
x = problem["path"]["lower_m"]
for _ in range(k):
    print(json.dumps({"evaluate": x}), flush=True)
    r = json.loads(sys.stdin.readline())
    assert r["type"] == "value" and r["feasible"], r
print(json.dumps({"final": x}), flush=True)
sys.stdin.readline()
