# The Python module against the command: the same numbers, keys and messages (python/README.md).
import json
import os
import sys

import numpy as np
import pytest

import areabench
from conftest import SOURCE, cli, cli_json, instance_file

MB06_PATH = [5, 80, 5, 80, 5, 80, 5, 80, 5, 80, 5]


def test_graph_matches_cli():
    for name in ("fig7-10.json", "small.json", "mb06-b5.json"):
        inst = areabench.load_instance(instance_file(name))
        g = inst.graph
        ref = cli_json("graph", instance_file(name), "--json")
        assert g["nodes"] == ref["nodes"]
        assert g["arc_count"] == ref["arcs"]
        assert g["arcs"].shape == (ref["arcs"], 2)
        assert g["paths"] == int(ref["paths"])  # exact, even beyond a double
        assert g["stages"] == ref["stages"]
        assert g["levels_m"].tolist() == ref["levels_m"]
        assert g["stage_spacing_m"] == ref["stage_spacing_m"]
        assert g["max_step_m"] == ref["max_step_m"]
        assert len(g["stage_levels_m"]) == g["stages"] + 1
        # Arcs run from stage k to stage k+1 (or into the artificial end node, the last one).
        end = g["nodes"] - 1
        st = g["node_stage"]
        for a, b in g["arcs"]:
            assert b == end or st[b] == st[a] + 1
    # Fig. 7-10 of the thesis: 17 nodes, 46 arcs, 139 paths.
    g = areabench.load_instance(instance_file("fig7-10.json")).graph
    assert (g["nodes"], g["arc_count"], g["paths"]) == (17, 46, 139)


def test_instance_arrays(mb06):
    svp = mb06.svp
    nz, nr = len(svp["depth_m"]), len(svp["range_m"])
    assert svp["mean_m_s"].shape == (nz, nr)
    assert svp["sigma_m_s"].shape == (len(svp["sigma_depth_m"]), len(svp["sigma_range_m"]))
    assert np.all(np.diff(svp["depth_m"]) > 0) and np.all(np.diff(svp["range_m"]) > 0)
    assert 1400 < svp["mean_m_s"].mean() < 1600 and np.all(svp["sigma_m_s"] >= 0)
    b = mb06.bathymetry
    assert b.ndim == 2 and b.shape[1] == 2 and np.all(b[:, 1] > 0)
    assert mb06.stages == 10 and mb06.name == cli_json("validate", instance_file("mb06-b5.json"), "--json")["name"]


def test_evaluate_equals_cli_to_the_last_bit(mb06):
    prob = areabench.Problem(mb06, "svp_path")
    assert prob.sense == "max" and prob.space == "graph_path" and prob.objective == "svp_variance"
    before = prob.evaluations
    r = prob.evaluate(np.array(MB06_PATH, dtype=float))
    assert prob.evaluations == before + 1
    ref = cli_json("evaluate", instance_file("mb06-b5.json"), "--path", ",".join(map(str, MB06_PATH)), "--json")
    assert r["objective"] == "svp_variance.reduction"
    assert r["value"] == ref["objectives"]["svp_variance.reduction"]["value"]
    for name, v in r["objectives"].items():
        assert v["value"] == ref["objectives"][name]["value"], name  # bit for bit
        assert v["unit"] == ref["objectives"][name]["unit"]
    assert r["unit"] == "(m/s)^2*m^2"
    # A list works as well as an array.
    assert prob.evaluate(MB06_PATH)["value"] == r["value"]


def test_bounds_and_continuous_depths(mb06):
    prob = areabench.Problem(mb06, "svp_path")
    lo, hi = prob.bounds
    assert lo.shape == (mb06.stages + 1,) and lo[0] == hi[0] == mb06.auv["start_depth_m"]
    assert lo[1] == mb06.auv["depth_min_m"] and hi[1] == mb06.auv["depth_max_m"]
    assert "continuous_depths" in prob.spaces
    z = [5.0] + [7.5] * mb06.stages  # between the 10-m levels
    assert prob.evaluate(z)["value"] > 0


def test_solve_summary_like_cli():
    f = instance_file("small.json")
    prob = areabench.Problem(f, "svp_path")
    out = areabench.solve(prob, "lookback:n=2", seed=3)
    ref = cli_json("solve", f, "--solver", "lookback:n=2", "--seed", "3", "--json")
    assert set(out) == set(ref)
    assert out["status"] == ref["status"] == "feasible"
    assert out["path_m"] == ref["path_m"]
    assert out["objectives"] == ref["objectives"]
    assert out["solver"] == "lookback:n=2" and out["seed"] == 3 and out["problem"] == "svp_path"
    assert set(out["stats"]) == set(ref["stats"])
    # The solve's evaluations are counted on the problem too.
    assert prob.evaluations == out["evaluations"] > 0
    # Keywords are solver parameters; exhaustive proves the optimum and is >= the look-back.
    best = areabench.solve(prob, "exhaustive")
    assert best["status"] == "optimal"
    assert best["objectives"]["svp_variance.reduction"]["value"] >= out["objectives"]["svp_variance.reduction"]["value"]


@pytest.mark.parametrize("solver", ["nlopt", "ompl", "ipopt"])
def test_other_plugin_solvers_from_python(solver):
    if solver not in areabench.list_solvers():
        pytest.skip(f"{solver} is not built (AREABENCH_WITH_* off)")
    prob = areabench.Problem(instance_file("fig7-10.json"), "svp_path")
    out = areabench.solve(prob, solver, time_limit=3, seed=1)
    assert out["status"] in ("feasible", "timeout", "optimal"), out["message"]
    assert out["objectives"]["svp_variance.reduction"]["value"] > 0
    prob.check(out["path_m"])


def test_plugin_solver_from_python():
    # ga lives in a plugin: the module finds the build tree's plugins through its own location.
    prob = areabench.Problem(instance_file("fig7-10.json"), "svp_path")
    out = areabench.solve(prob, "ga", pop=20, time_limit=5, max_evals=400, seed=2)
    assert out["status"] in ("feasible", "timeout"), out["message"]
    assert out["solver"] == "ga:pop=20" and out["evaluations"] > 0
    prob.check(out["path_m"])


def test_yoyo_params_like_cli(mb06):
    prob = areabench.Problem(mb06, "yoyo_params", truths=2)
    assert prob.space == "integer_real" and prob.sense == "min"
    assert [v["name"] for v in prob.variables] == ["p", "gamma"]
    r = prob.evaluate({"p": 20, "gamma": 0.5})
    ref = cli_json("evaluate", instance_file("mb06-b5.json"), "--problem", "yoyo_params:truths=2",
                   "--params", "p=20,gamma=0.5", "--json")
    assert r["objectives"] == ref["objectives"]
    assert prob.evaluate([20, 0.5])["value"] == r["value"]
    with pytest.raises(areabench.InputError, match="gamma"):
        prob.evaluate({"p": 20})


def test_input_errors_carry_cli_messages(tmp_path):
    bad = tmp_path / "bad.json"
    text = open(instance_file("small.json")).read().replace('"speed_m_s": 1.54', '"speed_m_s": -1')
    assert text != open(instance_file("small.json")).read()
    bad.write_text(text)
    code, _, err = cli("validate", str(bad), check=False)
    assert code == 2
    with pytest.raises(areabench.InputError) as e:
        areabench.load_instance(str(bad))
    assert "areabench: " + str(e.value) == err.strip()
    assert isinstance(e.value, areabench.Error) and isinstance(e.value, ValueError)
    with pytest.raises(areabench.InputError, match="nope.json"):
        areabench.load_instance(str(tmp_path / "nope.json"))
    inst = areabench.load_instance(instance_file("small.json"))
    with pytest.raises(areabench.InputError, match="unknown problem 'no_such'"):
        areabench.Problem(inst, "no_such")
    with pytest.raises(areabench.InputError, match="bogus"):
        areabench.Problem(inst, "svp_path", bogus=1)
    prob = areabench.Problem(inst, "svp_path")
    with pytest.raises(areabench.InputError, match="unknown solver"):
        areabench.solve(prob, "no_such_solver")
    code, _, err = cli("solve", instance_file("small.json"), "--solver", "lookback:n=-1", check=False)
    with pytest.raises(areabench.InputError) as e:
        areabench.solve(prob, "lookback", n=-1)
    assert code == 2 and "areabench: " + str(e.value) == err.strip()
    with pytest.raises(areabench.InputError, match="time_limit"):
        areabench.solve(prob, "lookback", time_limit=-1)
    # An infeasible path: the CLI's exit 2, InfeasibleError here (an InputError); not counted.
    n = prob.evaluations
    bad_path = [5, 80, 5, 80, 5, 80, 5]
    code, _, err = cli("evaluate", instance_file("small.json"), "--path", ",".join(map(str, bad_path)), check=False)
    with pytest.raises(areabench.InfeasibleError) as e:
        prob.evaluate(bad_path)
    assert code == 2 and str(e.value) in err
    assert prob.evaluations == n
    with pytest.raises(ValueError):
        prob.evaluate([[5, 5], [5, 5]])
    # A problem that does not apply to the instance (no acoustic set-up, no routing block).
    code, _, err = cli("solve", instance_file("fig7-10.json"), "--problem", "linear_tl_path", "--solver", "lookback",
                       check=False)
    if code == 2:
        with pytest.raises(areabench.InputError) as e:
            areabench.Problem(instance_file("fig7-10.json"), "linear_tl_path")
        assert "areabench: " + str(e.value) == err.strip()


def test_gil_released_during_evaluate(mb06):
    # Two threads evaluating at once finish (no deadlock) and agree with the serial value.
    import threading
    prob = areabench.Problem(mb06, "svp_path")
    ref = prob.evaluate(MB06_PATH)["value"]
    vals = []
    ts = [threading.Thread(target=lambda: vals.append(prob.evaluate(MB06_PATH)["value"])) for _ in range(4)]
    for t in ts:
        t.start()
    for t in ts:
        t.join()
    assert vals == [ref] * 4


def test_plugin_search_path_is_the_modules():
    # The interpreter's folder says nothing about areabench: the module's own file places it (here
    # the build tree, whose plugin folder holds the ga plugin).
    dirs = areabench.plugin_search_path()
    exe_rel = os.path.normpath(os.path.join(os.path.dirname(os.path.realpath(sys.executable)), "..", "lib",
                                            "areabench", "plugins"))
    assert exe_rel not in dirs
    assert any(os.path.isfile(os.path.join(d, "areabench_plugin_pagmo.so")) for d in dirs)
