# areabench.RoutingEnv on the small two-regime instance: the environment's costs are the ones the
# problem's test evaluation gives kernel_q and the static base path, truth by truth, and its CTD
# samples drive `areabench route` to kernel_q's own decisions.
import json
import os

import numpy as np
import pytest

import areabench
from conftest import cli, instance_file

# RoutingEnv follows the problem's seeding (python/README.md): the default disjoint streams
# (truth t = test truth t of test_key's stream) and the legacy single stream (truth ids as before).
PROBLEM = {"test_truths": 4, "realizations": 4}


@pytest.fixture(scope="module", params=["streams", "legacy"])
def routing(tmp_path_factory, request):
    d = tmp_path_factory.mktemp("routing")
    prob = areabench.Problem(instance_file("thermocline-regimes.json"), "adaptive_routing", seeding=request.param,
                             **PROBLEM)
    kq = areabench.solve(prob, "kernel_q", T_train=8, policy_out=str(d / "kq.json"))
    assert kq["status"] == "feasible", kq["message"]
    return prob, kq, str(d / "kq.json")


def follow(env, truth, candidate):
    """Flies `candidate` of the tree on `truth`; returns (cost, observations at decisions)."""
    obs = env.reset(truth)
    seen = [obs]
    cand = env.candidates[candidate]
    while not env.done:
        obs, cost, done = env.step(cand[obs["stage"] + 1])
        assert done == env.done and (cost == 0.0) == (not done)
        seen.append(obs)
    return env.cost, seen


def test_costs_equal_the_test_evaluation(routing):
    prob, kq, policy_file = routing
    env = areabench.RoutingEnv(prob, policy=open(policy_file).read())
    r = kq["routing"]
    assert env.candidates == r["candidates_m"] and env.test_truths == 4
    # Without a policy: the tree the routing solvers build by default (kernel_q's here).
    assert areabench.RoutingEnv(prob).candidates == r["candidates_m"]
    assert env.unit == r["unit"]
    for i, t in enumerate(r["test_truths"]):
        base, _ = follow(env, t, 0)
        assert base == r["base_cost"][i]            # bit for bit
        chosen, _ = follow(env, t, r["chosen"][i])
        assert chosen == r["policy_cost"][i]
    # score(): a policy that always flies the base path scores the static base cost.
    s = env.score(lambda obs: env.candidates[0][obs["stage"] + 1])
    assert s["costs"] == r["base_cost"]
    assert s["mean"] == pytest.approx(np.mean(r["base_cost"]), rel=1e-12)


def test_samples_drive_route_to_kernel_q_decisions(routing, tmp_path):
    prob, kq, policy_file = routing
    env = areabench.RoutingEnv(prob, policy=open(policy_file).read())
    r = kq["routing"]
    inst = prob.instance
    for i, t in enumerate(r["test_truths"]):
        cand = env.candidates[r["chosen"][i]]
        _, seen = follow(env, t, r["chosen"][i])
        first = seen[0]
        assert first["stage"] >= 0 and first["path_m"] == cand[: first["stage"] + 1]
        prev = 0
        for obs in seen:
            S = obs["samples"]
            assert S.shape[1] == 3 and len(S) >= prev and obs["new_samples"] == len(S) - prev
            prev = len(S)
            if len(S):
                assert np.all(np.diff(S[:, 0]) >= 0) and S[-1, 0] <= obs["stage"] * inst.graph["stage_spacing_m"] + 1e-6
                assert np.all((S[:, 2] > 1400) & (S[:, 2] < 1600))
            if obs["choices_m"] and len(obs["choices_m"]) > 1:
                csv = tmp_path / f"ctd_{t}_{obs['stage']}.csv"
                csv.write_text("r_m,z_m,c_m_s\n" + "".join(f"{a!r},{b!r},{c!r}\n" for a, b, c in S))
                _, out, _ = cli("route", "--policy", policy_file, "--data", str(csv), "--json")
                nxt = json.loads(out)["next_waypoint"]["depth_m"]
                assert nxt == pytest.approx(cand[obs["stage"] + 1], abs=1e-9), (t, obs["stage"])
        assert len(seen[-1]["samples"]) > 0 and seen[-1]["choices_m"] == []


def test_bad_steps_and_problems(routing):
    prob, kq, policy_file = routing
    env = areabench.RoutingEnv(prob, policy=open(policy_file).read())
    with pytest.raises(areabench.Error):
        env.step(5.0)  # before reset
    obs = env.reset(0)
    if not env.done:
        with pytest.raises(areabench.InputError, match="next waypoints"):
            env.step(-123.0)
    with pytest.raises(areabench.InputError, match="adaptive_routing"):
        areabench.RoutingEnv(areabench.Problem(instance_file("small.json"), "svp_path"))
    with pytest.raises(areabench.InfeasibleError):
        areabench.RoutingEnv(prob, candidates=[[5.0] * 3])


def test_streams_are_other_truths(routing):
    prob, kq, policy_file = routing
    env = areabench.RoutingEnv(prob, policy=open(policy_file).read())
    test0 = env.reset(0)
    assert test0["stream"] == "test"
    s_test = test0["samples"].copy()
    train0 = env.reset(0, "train")
    assert train0["stream"] == "train" and train0["samples"].shape == s_test.shape
    assert not np.array_equal(train0["samples"][:, 2], s_test[:, 2])  # another truth, same positions
    assert np.array_equal(train0["samples"][:, :2], s_test[:, :2])
    val = env.score(lambda obs: env.candidates[0][obs["stage"] + 1], truths=[0, 1], stream="validation")
    assert val["costs"] != kq["routing"]["base_cost"][:2]
    with pytest.raises(areabench.InputError, match="stream"):
        env.reset(0, "tset")
