# Ask-tell tasks of a suite: the library counts, enforces the budget and writes the runs into the
# results database, where `areabench compare` shows them beside the built-in solvers.
import json
import os
import subprocess
import sys

import numpy as np
import pytest

import areabench
from conftest import CLI, SOURCE, cli, cli_json

SUITE = os.path.join(SOURCE, "instances", "suites", "python-smoke.json")


def random_path(graph, rng):
    """A random start-to-end path of the graph, as depths z0..zN."""
    succ = {}
    for a, b in graph["arcs"]:
        succ.setdefault(int(a), []).append(int(b))
    end, node, z = graph["nodes"] - 1, 0, []
    while node != end:
        z.append(float(graph["node_depth_m"][node]))
        node = rng.choice(succ[node])
    return z


def test_budget_counting_and_database(tmp_path):
    db = str(tmp_path / "py.sqlite")
    suite = areabench.Suite(SUITE, db=db)
    assert suite.name == "python-smoke" and suite.problems == ["svp_path"]
    rng = np.random.default_rng(1)
    seen = []
    for task in suite.tasks("py_random", version="1.0"):
        assert task.solver == "py_random:version=1.0"
        assert task.budget["max_evaluations"] == 300 and task.budget["time_limit_s"] == 5
        assert task.sense == "max" and task.space == "graph_path"
        lo, hi = task.bounds
        best = -np.inf
        while not task.budget_exhausted:
            v = task.evaluate(random_path(task.graph, rng))
            best = max(best, v)
        assert task.evaluations == 300 and task.evaluations_left == 0 and task.last["budget_exhausted"]
        with pytest.raises(areabench.BudgetExhausted):
            task.evaluate(random_path(task.graph, rng))
        assert task.evaluations == 300  # refused, not counted
        assert task.best_value == best
        out = task.finish()
        assert out["recorded"] is True and out["evaluations"] == 300
        assert out["status"] == "timeout" and out["solver"] == "py_random:version=1.0"
        assert out["objectives"]["svp_variance.reduction"]["value"] == best
        assert task.finish() is out  # idempotent
        seen.append((task.instance.name, task.repetition, task.seed))
    assert len(seen) == 4 and len({s[2] for s in seen}) == 4  # 2 instances x 2 repetitions, own seeds
    # Resume: every run is recorded, nothing left to do.
    assert list(areabench.Suite(SUITE, db=db).tasks("py_random", version="1.0")) == []
    # compare reads them like any run.
    rows = cli_json("compare", "--db", db, "--format", "json")
    text = json.dumps(rows)
    assert "py_random:version=1.0" in text


def test_infeasible_counted_and_finish_with_answer(tmp_path):
    db = str(tmp_path / "py.sqlite")
    task = next(iter(areabench.Suite(SUITE, db=db).tasks("py_answer")))
    n = task.evaluations
    with pytest.raises(areabench.InfeasibleError):
        task.evaluate([task.bounds[0][0]] + [1e4] * (len(task.bounds[0]) - 1))
    assert task.evaluations == n + 1 and task.last["status"] == "infeasible"
    z = random_path(task.graph, np.random.default_rng(2))
    full = task.evaluate(z, objectives=True)
    assert full["status"] == "ok" and "svp_variance.prior_total" in full["objectives"]
    out = task.finish(z)  # the solver's own answer, re-scored
    assert out["status"] == "feasible" and out["path_m"] == z
    assert out["objectives"]["svp_variance.reduction"]["value"] == full["value"]
    with pytest.raises(areabench.Error):
        task.evaluate(z)  # finished


def test_bad_suite_and_name(tmp_path):
    with pytest.raises(areabench.InputError, match="nope.json"):
        areabench.Suite(str(tmp_path / "nope.json"))
    with pytest.raises(areabench.InputError):
        next(iter(areabench.Suite(SUITE, db=str(tmp_path / "x.sqlite")).tasks("lookback")))  # a built-in's name


def test_de_example_beside_builtin_solvers(tmp_path):
    db = str(tmp_path / "de.sqlite")
    cli("run", SUITE, "--db", db, "--jobs", "2")
    env = dict(os.environ)
    p = subprocess.run([sys.executable, os.path.join(SOURCE, "examples", "python", "de_suite.py"), SUITE, "--db", db],
                       capture_output=True, text=True, env=env, timeout=600)
    assert p.returncode == 0, p.stderr
    assert len(p.stdout.strip().splitlines()) == 4
    _, md, _ = cli("compare", "--db", db, "--format", "md")
    import scipy
    for name in (f"scipy_de:version={scipy.__version__}", "lookback", "ga"):
        assert name in md, name
