#!/usr/bin/python3
"""SciPy's differential_evolution on FlapIR's analytic problems, with FlapIR's comparison
settings (rand/1/bin, F = 0.5, CR = 0.9, 50 members, 10 variables, no polishing, no tolerance
stop, random initialisation), at a fixed evaluation budget, over 101 seeds by default. Prints CSV rows like
tests/benchmarks/de_comparison.
Usage: compare_de.py [budget [seeds]]      run SciPy
       compare_de.py --table CSV...        median table (markdown) of such CSV files, with
                                           Mann-Whitney p-values against FlapIR rand/1/bin;
                                           values below 1e-12 are the optimum to rounding and tie"""
import sys

import numpy as np
from scipy.optimize import differential_evolution

DIMENSION, POPULATION, F, CR = 10, 50, 0.5, 0.9

PROBLEMS = {
    "sphere": ((-5.12, 5.12), lambda x: float(np.sum(x * x))),
    "rosenbrock": ((-5.0, 10.0), lambda x: float(np.sum(100.0 * (x[1:] - x[:-1] ** 2) ** 2 + (1.0 - x[:-1]) ** 2))),
    "rastrigin": ((-5.12, 5.12), lambda x: float(10.0 * len(x) + np.sum(x * x - 10.0 * np.cos(2.0 * np.pi * x)))),
    "ackley": ((-32.768, 32.768), lambda x: float(-20.0 * np.exp(-0.2 * np.sqrt(np.mean(x * x)))
                                                  - np.exp(np.mean(np.cos(2.0 * np.pi * x))) + 20.0 + np.e)),
}


def table(csv_files):
    """Markdown table of median final values, one row per problem and one column per optimiser;
    below each FlapIR-versus-peer pair, the two-sided Mann-Whitney U p-value of the per-seed
    values (small p: a real difference)."""
    from scipy.stats import mannwhitneyu
    rows, optimisers, budget = {}, [], ""
    for path in csv_files:
        with open(path) as f:
            for line in f.read().splitlines()[1:]:
                problem, optimiser, budget, median, best, worst, values = line.split(",")
                # Values below 1e-12 are the optimum to rounding: they tie.
                v = [max(float(x), 1e-12) for x in values.split(";")]
                rows.setdefault(problem, {})[optimiser] = (float(median), v)
                if optimiser not in optimisers:
                    optimisers.append(optimiser)
    seeds = len(next(iter(rows.values()))[optimisers[0]][1])
    out = ["| problem (10-D, %s evaluations, median of %d seeds) | %s |"
           % (budget, seeds, " | ".join(optimisers)), "|---|" + "---|" * len(optimisers)]
    ours = "FlapIR rand/1/bin"
    for problem, results in rows.items():
        cells = []
        for o in optimisers:
            if o not in results:
                cells.append("n/a")
                continue
            median, values = results[o]
            cell = "0 (< 1e-12)" if median < 1e-12 else "%.3g" % median
            if o != ours and ours in results and not o.startswith("FlapIR"):
                p = mannwhitneyu(results[ours][1], values, alternative="two-sided").pvalue
                cell += " (p = %.2g)" % p
            cells.append(cell)
        out.append("| %s | %s |" % (problem, " | ".join(cells)))
    return "\n".join(out)


def main():
    if len(sys.argv) > 1 and sys.argv[1] == "--table":
        print(table(sys.argv[2:]))
        return
    budget = int(sys.argv[1]) if len(sys.argv) > 1 else 50000
    seeds = int(sys.argv[2]) if len(sys.argv) > 2 else 101
    # SciPy evaluates popsize * n initial members and as many per generation.
    generations = budget // POPULATION - 1
    print("problem,optimiser,evaluations,median,best,worst,values")
    for name, (bounds, f) in PROBLEMS.items():
        for updating in ("deferred", "immediate"):
            finals = []
            for seed in range(1, seeds + 1):
                r = differential_evolution(f, [bounds] * DIMENSION, strategy="rand1bin",
                                           maxiter=generations, popsize=POPULATION // DIMENSION,
                                           mutation=F, recombination=CR, tol=0.0, atol=0.0,
                                           polish=False, init="random", seed=seed,
                                           updating=updating)
                finals.append(r.fun)
            s = sorted(finals)
            print(f"{name},SciPy {updating} rand/1/bin,{budget},{s[seeds // 2]:.6e},"
                  f"{s[0]:.6e},{s[-1]:.6e}," + ";".join(f"{v:.6e}" for v in finals))
            sys.stdout.flush()


if __name__ == "__main__":
    main()
