"""SciPy's differential_evolution on FlapIR's analytic problems, in de_comparison's CSV format.

Usage: PYTHONPATH=build/python /usr/bin/python3 tests/benchmarks/scipy_comparison.py DIMENSION BUDGET SEEDS
           [POPULATION...]   (default 20 50 100; rows of separate runs concatenate)

The same functions as tests/benchmarks/de_comparison (flapir.TestProblem), the same budget and
seeds, and, like the other fixed-population peers, populations of 20, 50 and 100 (the initial
population a Latin hypercube sample of that size, SciPy's default kind of start; its default
size, 15 x DIMENSION, is 150 or 450 here). SciPy 1.10 at its defaults otherwise: best1bin,
mutation dithered in (0.5, 1), recombination 0.7; tol = atol = 0 so that only the budget stops
it (or a population of equal values), no polish (it would spend evaluations beyond the budget);
vectorized, hence updating="deferred" (the whole generation evaluated at once). Prints one CSV
row per problem and population: the final best value of each seed.
"""

import statistics
import sys
import warnings

import numpy as np
from scipy.optimize import differential_evolution
from scipy.stats import qmc

import flapir

POPULATIONS = (20, 50, 100)

dimension, budget, seeds = int(sys.argv[1]), int(sys.argv[2]), int(sys.argv[3])
populations = [int(p) for p in sys.argv[4:]] or POPULATIONS
print("problem,dimension,optimiser,population,evaluations,median,best,worst,values")
for name in flapir.test_problem_names:
    problem = flapir.TestProblem(name, dimension)
    for population in populations:
        finals = []
        for seed in range(1, seeds + 1):
            start = qmc.LatinHypercube(d=dimension, seed=seed).random(population)
            start = problem.lower + start * (problem.upper - problem.lower)
            used = [0]

            def objective(xs):
                used[0] += xs.shape[1]
                return problem(xs)

            with warnings.catch_warnings():
                warnings.simplefilter("ignore")  # "differential_evolution: the 'workers' keyword has overridden..."
                result = differential_evolution(objective, problem.bounds, init=start,
                                                maxiter=budget // population - 1, tol=0, atol=0,
                                                polish=False, vectorized=True, updating="deferred",
                                                seed=seed)
            assert used[0] <= budget, (name, population, used[0])
            finals.append(result.fun)
        values = ";".join("%.6e" % v for v in finals)
        print("%s,%d,scipy differential_evolution,%d,%d,%.6e,%.6e,%.6e,%s" % (
            name, dimension, population, budget, statistics.median(finals), min(finals), max(finals),
            values), flush=True)
