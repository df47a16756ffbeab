#!/usr/bin/python3
"""Test solver for the ask-tell pipe: one well-behaved or misbehaving mode per argv[1].
(AREABENCH_PIPE_RECORD=FILE appends every message, both ways, to FILE.)
ok           shallowest path, a few mutations, final answer (like the example)
hang         reads the problem, then sleeps ignoring SIGTERM (the runner must SIGKILL it)
crash        evaluates once, writes to stderr, dies of SIGSEGV
garbage      evaluates once, then writes a line that is not JSON
infeasible   evaluates an infeasible path (answered feasible=false), sends it as final
overbudget   ignores budget_exhausted and stop, keeps evaluating, never answers
early        evaluates once, exits 0 without a final answer
stderr       writes 20 MB to stderr while evaluating, then answers (must not block the runner)
done         evaluates twice, then {"done": true} (the best so far is the answer)
slow         evaluates once per 0.2 s until the time budget runs out, then answers
"""
import json, os, signal, sys, time

mode = sys.argv[1]

record = os.environ.get("AREABENCH_PIPE_RECORD")  # every message, both ways, as JSON lines

def log(direction, text):
    if record:
        with open(record, "a") as f:
            f.write(json.dumps({"from": direction, "message": json.loads(text)}) + "\n")

def send(m):
    text = json.dumps(m)
    log("process", text)
    sys.stdout.write(text + "\n")
    sys.stdout.flush()

def receive():
    line = sys.stdin.readline()
    if line:
        log("runner", line)
    return json.loads(line) if line else None

def ask(m):
    send(m)
    return receive()

problem = receive()
lo = problem["path"]["lower_m"]
hi = problem["path"]["upper_m"]
x = list(lo)
if mode == "hang":
    signal.signal(signal.SIGTERM, signal.SIG_IGN)
    while True:
        time.sleep(10)
r = ask({"evaluate": x})
if mode == "crash":
    sys.stderr.write("about to crash: segfault in my_solver\n")
    sys.stderr.flush()
    os.kill(os.getpid(), signal.SIGSEGV)
if mode == "garbage":
    sys.stdout.write("hello, this is not json\n")
    sys.stdout.flush()
    time.sleep(30)
if mode == "infeasible":
    bad = list(x)
    bad[len(bad) // 2] = hi[len(hi) // 2] + 1000.0  # far below the lower bound LB
    r = ask({"evaluate": bad})
    sys.stderr.write("reply: " + json.dumps(r) + "\n")
    assert r["feasible"] is False and r["value"] is None and "message" in r
    r = ask({"final": bad})
    sys.exit(0)
if mode == "overbudget":
    while True:
        r = ask({"evaluate": x})
        if r is None:
            time.sleep(30)
if mode == "early":
    sys.exit(0)
if mode == "stderr":
    chunk = "x" * 1023 + "\n"
    for i in range(20 * 1024):
        sys.stderr.write(chunk)
        if i % 1024 == 0:
            r = ask({"evaluate": x})
    sys.stderr.write("the end of stderr\n")
if mode == "done":
    r = ask({"evaluate": x, "objectives": True})
    assert "objectives" in r, r
    r = ask({"done": True})
    sys.exit(0)
if mode == "slow":
    while r["type"] == "value" and not r["budget_exhausted"] and (r["time_left_s"] is None or r["time_left_s"] > 0.3):
        time.sleep(0.2)
        r = ask({"evaluate": x})
# ok (and stderr, slow): mutate one waypoint at a time inside the box, keep the best
best, fbest = list(x), r["value"]
sign = 1 if problem["sense"] == "max" else -1
k = 1
while r["type"] == "value" and not r["budget_exhausted"] and mode == "ok":
    y = list(best)
    y[k] = min(hi[k], y[k] + 10.0)
    k = k % (len(y) - 1) + 1
    r = ask({"evaluate": y})
    if r["type"] == "value" and r["feasible"] and sign * r["value"] > sign * fbest:
        best, fbest = y, r["value"]
res = ask({"final": best})
sys.stderr.write("result: " + json.dumps(res) + "\n")
