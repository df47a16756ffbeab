#!/usr/bin/python3
"""scipy's differential evolution, benchmarked by areabench beside its built-in solvers.

Every task of the suite (instance x problem x repetition, with the suite's budget and seed) is
solved on the continuous_depths space: DE proposes z1..zN within [UB, LB], the path is repaired
to the pitch limit and scored by areabench (task.evaluate counts, enforces the budget and records
the anytime curve); task.finish writes the run into the results database, so that

    areabench compare --db DB

lists "scipy_de:version=<scipy version>" next to lookback and ga.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/de_suite.py \\
        instances/suites/python-smoke.json --db /tmp/py.sqlite
"""
import argparse

import numpy as np
import scipy
import scipy.optimize

import areabench


class OutOfBudget(Exception):
    pass


def repair(z0, z, max_step):
    """z1..zN -> z0..zN with every step within the pitch limit (depth bounds kept by DE)."""
    path = [z0]
    for zk in z:
        path.append(float(np.clip(zk, path[-1] - max_step, path[-1] + max_step)))
    return np.array(path)


def solve_task(task, popsize):
    lo, hi = task.bounds                       # z0 fixed: lo[0] == hi[0]
    step = task.graph["max_step_m"]            # Δr·tan(θmax)
    sign = -1.0 if task.sense == "max" else 1.0  # DE minimises
    best = {"x": None, "f": np.inf}

    def f(z):
        if task.budget_exhausted:
            raise OutOfBudget
        x = repair(lo[0], z, step)
        try:
            v = sign * task.evaluate(x)
        except areabench.InfeasibleError:     # e.g. the seabed clearance: counted, no value
            return 1e30
        except areabench.BudgetExhausted:
            raise OutOfBudget
        if v < best["f"]:
            best.update(x=x, f=v)
        return v

    try:
        scipy.optimize.differential_evolution(f, list(zip(lo[1:], hi[1:])), popsize=popsize, maxiter=10**6,
                                              tol=0, polish=False, seed=task.seed % 2**32)
    except OutOfBudget:
        pass
    return task.finish(best["x"])  # re-scored by areabench, written to the database


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("suite")
    ap.add_argument("--db", default="results/areabench.sqlite")
    ap.add_argument("--popsize", type=int, default=8)
    a = ap.parse_args()
    for task in areabench.Suite(a.suite, db=a.db).tasks("scipy_de", version=scipy.__version__):
        r = solve_task(task, a.popsize)
        print(f"{task.instance.name:12s} {task.problem:10s} rep {task.repetition}: {r['status']:8s} "
              f"best {task.best_value:.6g} {task.unit} ({r['evaluations']} evaluations)")


if __name__ == "__main__":
    main()
