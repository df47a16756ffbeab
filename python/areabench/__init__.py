"""areabench: benchmark optimization solvers on the AUV sampling problems of Wang (MIT 2007).

The same library code as the ``areabench`` command: instances, problems, the shared objectives
(every value computed by areabench, never by the caller), the registered solvers and the SQLite
results database. Reference: python/README.md.

    import areabench
    inst = areabench.load_instance("instances/mb06-b5.json")
    prob = areabench.Problem(inst, "svp_path")
    prob.evaluate([5, 80, 5, 80, 5, 80, 5, 80, 5, 80, 5])["value"]
    areabench.solve(prob, "lookback:n=2", time_limit=10, seed=1)["status"]
"""

import json as _json
import math as _math
import os as _os
import tempfile as _tempfile

from ._areabench import (  # noqa: F401  (re-exported)
    BudgetExhausted,
    Error,
    InfeasibleError,
    InputError,
    Instance,
    NumericalError,
    build_commit,
    load_instance,
    plugin_search_path,
    version,
)
from . import _areabench

__version__ = version()

__all__ = [
    "Error", "InputError", "InfeasibleError", "NumericalError", "Instance", "Problem",
    "load_instance", "solve", "list_solvers", "list_problems", "list_objectives", "spec",
    "version", "build_commit", "plugin_search_path", "RoutingEnv", "Suite", "Task", "BudgetExhausted",
]


def _spec_value(key, v):
    """A keyword argument as the text of a spec value (NAME:key=value,...)."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if not _math.isfinite(v):
            raise InputError(f"{key} = {v!r}: expected a finite number")
        return repr(v)
    if isinstance(v, str):
        if any(c in v for c in ",:="):
            raise InputError(f"{key} = {v!r}: a spec value cannot contain ',', ':' or '='")
        return v
    raise InputError(f"{key} = {v!r}: expected a bool, an int, a float or a str")


def spec(name, **params):
    """The spec text NAME[:key=value,...] of a solver, problem or objective with parameters.

    A name that already carries parameters ("lookback:n=2") is extended by the keywords."""
    if not isinstance(name, str) or not name:
        raise InputError(f"spec: expected a non-empty name, got {name!r}")
    if not params:
        return name
    items = ",".join(f"{k}={_spec_value(k, v)}" for k, v in params.items())
    return name + ("," if ":" in name else ":") + items


class Problem:
    """A problem on an instance: ``Problem(inst, "svp_path" | "linear_tl_path" | "yoyo_params" |
    "adaptive_routing", **params)``; ``inst`` may also be a path to an instance file.

    The keywords are the problem's parameters (``areabench list problems``), e.g.
    ``Problem(inst, "yoyo_params", evaluator="mc", truths=10)``. A problem that does not apply to
    the instance, an unknown name or parameter raises InputError with the CLI's message.
    """

    def __init__(self, instance, name="svp_path", **params):
        if isinstance(instance, (str, _os.PathLike)):
            instance = load_instance(_os.fspath(instance))
        if not isinstance(instance, Instance):
            raise InputError(f"Problem: expected an areabench.Instance or an instance file, got {type(instance).__name__}")
        self._p = _areabench._Problem(instance, spec(name, **params))

    # Description -------------------------------------------------------------------------
    name = property(lambda self: self._p.name, doc="problem name (svp_path, ...)")
    spec = property(lambda self: self._p.spec, doc="the spec it was built from (name:key=value,...)")
    instance = property(lambda self: self._p.instance, doc="the Instance")
    sense = property(lambda self: self._p.sense, doc='"max" or "min": the way the primary objective is optimised')
    objective = property(lambda self: self._p.objective, doc="name of the primary objective")
    unit = property(lambda self: self._p.unit, doc="unit of the primary objective")
    space = property(lambda self: self._p.space, doc="native decision space (graph_path, integer_real, policy)")
    spaces = property(lambda self: self._p.spaces, doc="every decision space a solution may be given in")
    graph = property(lambda self: self._p.graph, doc="path problems: the path graph (dict of arrays), else None")
    levels_m = property(lambda self: self._p.levels_m, doc="path problems: the graph's depth levels (m), else None")
    bounds = property(lambda self: self._p.bounds,
                      doc="(lower, upper) arrays: path problems z0..zN (z0 fixed, then [UB, LB]); "
                          "parameter problems one entry per variable; None for policies")
    variables = property(lambda self: self._p.variables,
                         doc="parameter problems: [{name, unit, integer, lower, upper, grid}]")
    default_point = property(lambda self: self._p.default_point,
                             doc="parameter problems: a reference point (yoyo: the empirical (20, 0.5))")
    evaluations = property(lambda self: self._p.evaluations,
                           doc="objective evaluations counted by the library on this problem (evaluate and solve)")

    def check(self, x):
        """Raise InfeasibleError naming the broken constraint, or return None."""
        self._p.check(x)

    def evaluate(self, x):
        """Score x by the shared objective code; one counted evaluation.

        x: a path z0..zN in metres (path problems, graph levels or continuous depths), the
        parameters (a sequence in variable order or a dict by name; yoyo_params) or the policy
        file's JSON text (adaptive_routing). Returns {"objective", "value", "unit",
        "objectives": {name: {"value", "unit"}}}, the primary figure first as in
        ``areabench evaluate --json``. An infeasible x raises InfeasibleError (not counted)."""
        if self._p.space == "policy" and isinstance(x, dict):
            x = _json.dumps(x)
        return self._p.evaluate(x)

    def __repr__(self):
        return f"<areabench.Problem {self.spec} on '{self.instance.name}'>"


def _problem(p):
    if isinstance(p, Problem):
        return p._p
    raise InputError(f"expected an areabench.Problem, got {type(p).__name__}")


def _write_atomic(path, text):
    path = _os.fspath(path)
    folder = _os.path.dirname(path) or "."
    _os.makedirs(folder, exist_ok=True)
    fd, tmp = _tempfile.mkstemp(dir=folder, prefix=_os.path.basename(path) + ".tmp.")
    try:
        with _os.fdopen(fd, "w") as f:
            f.write(text)
        _os.chmod(tmp, 0o644)
        _os.replace(tmp, path)
    except BaseException:
        if _os.path.exists(tmp):
            _os.unlink(tmp)
        raise


def solve(problem, solver, time_limit=0, max_evals=-1, seed=1, init=None, policy_out=None, **params):
    """Run a registered solver (``areabench list solvers``) through the run protocol.

    ``solver`` is a spec ("lookback:n=2"); keywords not named here are its parameters
    (``solve(prob, "ga", pop=40)``). time_limit in seconds (0: none), max_evals (-1: none),
    seed, init (a warm start as for evaluate). Returns the dict of ``areabench solve --json``
    (status, message, path_m, wall_s, evaluations, objectives, stats, ...). A solver that fails
    is a result (status error / invalid / unsupported), not an exception; bad input raises
    InputError. policy_out (adaptive_routing): write the policy file there (atomic)."""
    p = _problem(problem)
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0 or seed > 2**63 - 1:
        raise InputError(f"seed = {seed!r}: expected an integer in [0, 2^63-1]")
    if isinstance(max_evals, bool) or not isinstance(max_evals, int):
        raise InputError(f"max_evals = {max_evals!r}: expected an integer >= 1, or -1 for none")
    try:
        time_limit = float(time_limit)
    except (TypeError, ValueError):
        raise InputError(f"time_limit = {time_limit!r}: expected a finite number of seconds >= 0 (0: no limit)") from None
    if p.space == "policy" and isinstance(init, dict):
        init = _json.dumps(init)
    text, policy = p._solve(spec(solver, **params), time_limit, max_evals, seed, init)
    out = _json.loads(text)
    if policy_out is not None:
        if not policy:
            raise InputError("policy_out: only the adaptive_routing problem produces a policy (and only a valid one)")
        _write_atomic(policy_out, policy)
        out["routing"]["policy_file"] = _os.fspath(policy_out)
    return out


def list_solvers():
    """Names of the registered solvers (plugin solvers included)."""
    return _areabench._list("solvers")


def list_problems():
    return _areabench._list("problems")


def list_objectives():
    return _areabench._list("objectives")


class RoutingEnv:
    """The adaptive_routing problem as an environment: fly a candidate tree on one truth.

    ``RoutingEnv(problem_or_instance, candidates=None, policy=None, **problem_params)``: an
    ``adaptive_routing`` Problem (or an Instance / file, then built with ``problem_params``, e.g.
    ``test_truths=16, realizations=4``). The tree is ``candidates`` (paths z0..zN, [0] the base
    path), else the candidates of a policy file's JSON text ``policy`` (e.g. kernel_q's, from
    ``solve(..., policy_out=...)``), else the tree the routing solvers build by default.

    ``obs = env.reset(truth, stream="test")`` flies truth ``truth`` of the problem's ``stream``
    ("test", "train" or "validation", under the problem's ``seeding``; the test truths are
    0..test_truths-1, the ones ``solve`` scores kernel_q on: learn on "train" / "validation",
    report on "test") to the first decision node; ``obs, cost, done =
    env.step(z)`` flies to the next waypoint ``z`` (one of ``obs["choices_m"]``) and on to the next
    decision node. ``obs``: ``truth``, ``stream``, ``stage`` (waypoints flown), ``path_m``, ``samples`` ((n, 3)
    array of r_m, z_m, c_m_s: every CTD sample so far, in flight order, truth plus noise),
    ``new_samples`` (how many of them are new), ``choices_m``, ``candidates`` (still possible).
    ``cost`` is 0 until ``done``, then the problem's terminal cost of the path flown on that truth
    (``unit``), the number kernel_q's test evaluation uses for it."""

    def __init__(self, problem, candidates=None, policy=None, **problem_params):
        if not isinstance(problem, Problem):
            problem = Problem(problem, "adaptive_routing", **problem_params)
        elif problem_params:
            raise InputError("RoutingEnv: problem parameters go to Problem(...) when a Problem is given")
        if isinstance(policy, dict):
            policy = _json.dumps(policy)
        self.problem = problem
        self._e = _areabench._RoutingEnv(problem._p, candidates, policy)

    candidates = property(lambda self: self._e.candidates, doc="the tree's candidate paths z0..zN ([0]: base)")
    base_source = property(lambda self: self._e.base_source, doc="where the tree comes from")
    test_truths = property(lambda self: self._e.test_truths, doc="the problem's test truths: 0..test_truths-1")
    unit = property(lambda self: self._e.unit, doc="unit of the cost")
    done = property(lambda self: self._e.done)
    cost = property(lambda self: self._e.cost, doc="the terminal cost once done, else None")

    def reset(self, truth, stream="test"):
        return self._e.reset(truth, stream)

    def step(self, z):
        return self._e.step(float(z))

    def score(self, policy, truths=None, stream="test"):
        """Mean cost ± standard error of ``policy(obs) -> next waypoint`` over truths of ``stream``
        (default the test truths 0..test_truths-1); returns {"mean", "se", "costs", "unit"}."""
        truths = range(self.test_truths) if truths is None else truths
        costs = []
        for t in truths:
            obs = self.reset(t, stream)
            while not self.done:
                obs, _, _ = self.step(policy(obs))
            costs.append(self.cost)
        n = len(costs)
        mean = sum(costs) / n if n else 0.0
        se = (sum((c - mean) ** 2 for c in costs) / (n - 1) / n) ** 0.5 if n >= 2 else 0.0
        return {"mean": mean, "se": se, "costs": costs, "unit": self.unit}


class Task:
    """One run of a suite for a solver written in Python (``Suite(...).tasks(...)``).

    The problem is described as by Problem (``sense``, ``space``, ``bounds``, ``graph``,
    ``levels_m``, ``variables``, ...); ``instance``, ``problem`` (spec), ``budget``
    ({max_evaluations, time_limit_s}), ``seed``, ``repetition``, ``key``, ``solver`` (the stored
    spec ``name`` or ``name:version=V``). ``evaluate(x)`` scores a candidate (the float primary
    value; ``objectives=True``: the dict of ``last`` with every figure): counted, budget enforced
    (BudgetExhausted once it is spent: refused, not counted), the anytime curve recorded;
    InfeasibleError for a candidate that breaks a constraint (counted). ``finish(x=None)`` ends
    the run with the solver's answer x (or the best candidate evaluated), re-scored by areabench,
    writes it into the results database and returns the ``solve --json`` dict (plus
    ``"recorded"``)."""

    def __init__(self, spec, solver, version, recorder):
        self._t = _areabench._Task(spec, solver, version, recorder)
        self._summary = None

    def __getattr__(self, name):  # the description and the counters of the compiled task
        if name.startswith("_"):
            raise AttributeError(name)
        return getattr(self._t, name)

    def evaluate(self, x, objectives=False):
        if self._t.space == "policy" and isinstance(x, dict):
            x = _json.dumps(x)
        return self._t.evaluate(x, objectives)

    def finish(self, x=None):
        if self._summary is None:
            if self._t.space == "policy" and isinstance(x, dict):
                x = _json.dumps(x)
            text, recorded = self._t.finish(x)
            self._summary = _json.loads(text)
            self._summary["recorded"] = recorded
        return self._summary

    def __repr__(self):
        return f"<areabench.Task {self.solver} on '{self.instance.name}' {self.problem} rep {self.repetition}>"


class Suite:
    """A benchmark suite file (instances/suites/README.md) for a solver written in Python.

    ``for task in Suite(path, db=None).tasks("my_de", version="0.1"): ...`` yields one Task per
    (instance, problem, repetition), with the budget, repetitions and seeds ``areabench run``
    gives a solver entry of that name (the suite's ``{"external": ...}`` entry of the name, else the
    suite's own budget and repetitions). Runs already in the database are skipped (resume;
    ``resume=False`` yields them again, and their second record is refused). A task left
    unfinished when the loop moves on is finished with its best candidate. The database is
    ``db``, else ``$AREABENCH_DB``, else ``results/areabench.sqlite`` (as ``areabench run``);
    ``areabench compare --db DB`` then shows the solver beside the built-in ones."""

    def __init__(self, path, db=None):
        self._s = _areabench._Suite(_os.fspath(path))
        self.db = _os.fspath(db) if db is not None else _os.environ.get("AREABENCH_DB", "results/areabench.sqlite")

    name = property(lambda self: self._s.name)
    file = property(lambda self: self._s.file)
    seed = property(lambda self: self._s.seed)
    problems = property(lambda self: self._s.problems)
    instances = property(lambda self: self._s.instances, doc="instance names")

    def tasks(self, solver, version="", resume=True):
        recorder = self._s.recorder(self.db)
        for spec in self._s.task_specs(solver, version):
            if resume and recorder.recorded(spec.key):
                continue
            task = Task(spec, solver, version, recorder)
            yield task
            if not task.finished:
                task.finish()
