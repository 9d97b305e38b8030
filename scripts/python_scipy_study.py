#!/usr/bin/env python3
"""Example: a study run with SciPy's optimiser on flapir.Problem, against FlapIR's own optimiser
at equal budgets.

Usage: PYTHONPATH=build/python /usr/bin/python3 scripts/python_scipy_study.py
           [--run configs/default.yaml] [--seeds 3] [--out results/de_comparison]

For each seed, FlapIR's optimiser runs the run file as `flapir optimize` does (its algorithm,
its budget, its NLopt refinement; the run file's seed replaced). SciPy gets as many evaluations
as FlapIR's run used in all, spent the same way: differential_evolution (SciPy 1.10's defaults:
best1bin, popsize 15, mutation (0.5, 1), recombination 0.7, Lampinen's constraint handling;
one batch per generation on the problem's threads; polish off) on all but as many as FlapIR's
refinement used, then minimize (COBYLA, constrained) from its best design on the rest. Both
score the best feasible value of the first objective. Writes scipy_flapping.csv and .md.
"""

import argparse
import csv
import os
import re
import statistics
import tempfile
import time

import numpy as np
from scipy.optimize import differential_evolution, minimize

import flapir

here = os.path.dirname(os.path.abspath(__file__))
parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--run", default=os.path.join(here, "..", "configs", "default.yaml"))
parser.add_argument("--seeds", type=int, default=3)
parser.add_argument("--out", default="results/de_comparison")
args = parser.parse_args()

run_file = os.path.abspath(args.run)
text = open(run_file).read()
design = re.search(r"(?m)^design:\s*(\S+)", text).group(1)
# The run file with an absolute base design, so that a copy elsewhere reads the same design.
text = re.sub(r"(?m)^design:\s*\S+", "design: " + os.path.join(os.path.dirname(run_file), design), text)
problem = flapir.Problem(run_file)
sign = -1.0 if problem.maximize[0] else 1.0
objective = problem.objective_names[0]


def best_feasible(xs):
    e = problem.evaluate(np.atleast_2d(xs))
    values = np.where(e.feasible, e.objectives[:, 0], np.nan)
    return values


rows = []
with tempfile.TemporaryDirectory() as scratch:
    for seed in range(1, args.seeds + 1):
        seeded = os.path.join(scratch, f"seed{seed}.yaml")
        with open(seeded, "w") as f:
            f.write(re.sub(r"(?m)^(\s+seed:\s*)\d+", rf"\g<1>{seed}", text))
        run_dir = os.path.join(scratch, f"flapir{seed}")
        start = time.perf_counter()
        flapir.optimize(seeded, run_dir, progress=None, message=None)
        flapir_seconds = time.perf_counter() - start
        with open(os.path.join(run_dir, "evaluations.csv")) as f:
            stages = [row["stage"] for row in csv.DictReader(f)]
        budget, refinement = len(stages), stages.count("refine")
        with open(os.path.join(run_dir, "pareto.csv")) as f:
            best = next(csv.DictReader(f))
        flapir_value = float(best[objective])

        problem.evaluations = 0
        members = 15 * problem.dimension
        start = time.perf_counter()
        result = differential_evolution(problem, problem.bounds, constraints=problem.scipy_constraints(),
                                        popsize=15, maxiter=(budget - refinement) // members - 1,
                                        seed=seed, vectorized=True, updating="deferred", polish=False,
                                        tol=0)
        de_value = best_feasible(result.x)[0]
        de_evaluations = problem.evaluations
        local = minimize(problem, result.x, method="COBYLA", constraints=problem.scipy_constraints(),
                         options={"maxiter": max(1, budget - de_evaluations)})
        scipy_seconds = time.perf_counter() - start
        # The better feasible of the DE's best and the local search's end (SciPy 1.10's COBYLA
        # has no bounds: an end outside them does not count).
        inside = np.all((local.x >= problem.lower) & (local.x <= problem.upper))
        candidates = best_feasible(np.stack([result.x, local.x]) if inside else result.x)
        scipy_value = (np.nanmax(candidates) if problem.maximize[0] else np.nanmin(candidates)
                       ) if np.isfinite(candidates).any() else np.nan
        rows.append([seed, budget, flapir_value, problem.evaluations, de_value, scipy_value,
                     flapir_seconds, scipy_seconds])
        print(f"seed {seed}: FlapIR {flapir_value:.6g} ({budget} evaluations, {flapir_seconds:.0f} s), "
              f"SciPy DE {de_value:.6g} ({de_evaluations} evaluations), + COBYLA {scipy_value:.6g} "
              f"({problem.evaluations} evaluations, {scipy_seconds:.0f} s)", flush=True)

os.makedirs(args.out, exist_ok=True)
header = ["seed", "flapir_evaluations", f"flapir_{objective}", "scipy_evaluations",
          f"scipy_de_{objective}", f"scipy_{objective}", "flapir_time_s", "scipy_time_s"]
with open(os.path.join(args.out, "scipy_flapping.csv"), "w", newline="") as f:
    csv.writer(f).writerows([header, *rows])


def summary(values):
    finite = [v for v in values if np.isfinite(v)]
    if not finite:
        return "none feasible"
    return (f"{statistics.median(finite):.6g} (min {min(finite):.6g}, max {max(finite):.6g}"
            f"{', ' + str(len(values) - len(finite)) + ' infeasible' if len(finite) < len(values) else ''})")


name = os.path.relpath(run_file, os.path.join(here, ".."))
goal = "higher" if problem.maximize[0] else "lower"
with open(os.path.join(args.out, "scipy_flapping.md"), "w") as f:
    f.write(f"# {name}: FlapIR's optimiser against SciPy's differential_evolution\n\n"
            f"Produced by `scripts/python_scipy_study.py --seeds {args.seeds}` through the Python module. "
            f"Best feasible `{objective}` ({goal} is better) over seeds 1 to {args.seeds}: median (spread). "
            f"SciPy gets as many evaluations as FlapIR's run used (its DE and its NLopt refinement), "
            f"split the same way between differential_evolution and COBYLA from its best design.\n\n"
            f"| optimiser | evaluations (median) | {objective} | time per run (median, s) |\n|---|---|---|---|\n"
            f"| FlapIR (run file's settings: DE + NLopt) | {statistics.median(r[1] for r in rows):.0f} | "
            f"{summary([r[2] for r in rows])} | {statistics.median(r[6] for r in rows):.0f} |\n"
            f"| SciPy 1.10 differential_evolution (defaults), before COBYLA | | "
            f"{summary([r[4] for r in rows])} | |\n"
            f"| SciPy 1.10 differential_evolution + minimize (COBYLA) | {statistics.median(r[3] for r in rows):.0f} | "
            f"{summary([r[5] for r in rows])} | {statistics.median(r[7] for r in rows):.0f} |\n")
print(f"wrote {args.out}/scipy_flapping.csv and .md")
