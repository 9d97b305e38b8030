"""Python's overhead per design through flapir.Problem, against the evaluation itself.

Usage: PYTHONPATH=build/python /usr/bin/python3 tests/benchmarks/python_overhead.py [RUN_FILE] [N]

Evaluates N random designs of RUN_FILE (default configs/default.yaml) on one thread, as one
batch (Problem.evaluate) and one at a time (Problem.__call__, as scipy.optimize calls it). The
overhead is the wall time less the evaluations' own time (evaluate_safely's, which the batch
reports per design): argument conversion, the batch's dispatch, packing the results into NumPy
arrays, and the Python wrapper. Reports the median of 5 repetitions.
"""

import os
import statistics
import sys
import time

import numpy as np

import flapir

here = os.path.dirname(os.path.abspath(__file__))
run_file = sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "..", "..", "configs", "default.yaml")
n = int(sys.argv[2]) if len(sys.argv) > 2 else 200

problem = flapir.Problem(run_file, threads=1)
rng = np.random.default_rng(1)
xs = problem.lower + rng.random((n, problem.dimension)) * (problem.upper - problem.lower)
problem.evaluate(xs[:5])  # warm-up

batch, single, per_eval = [], [], []
for _ in range(5):
    start = time.perf_counter()
    e = problem.evaluate(xs)
    wall = time.perf_counter() - start
    batch.append((wall - e.seconds.sum()) / n)
    per_eval.append(e.seconds.mean())
    own = 0.0
    start = time.perf_counter()
    for x in xs:
        problem(x)
        own += problem._last.seconds[0]
    single.append((time.perf_counter() - start - own) / n)

evaluation = statistics.median(per_eval)
print(f"run file {os.path.relpath(run_file)}, {n} designs, 1 thread, median of 5")
print(f"one evaluation:                     {evaluation * 1e3:9.3f} ms")
for name, values in (("Problem.evaluate (one batch)", batch), ("Problem.__call__ (one at a time)", single)):
    overhead = statistics.median(values)
    print(f"overhead per design, {name:33s} {overhead * 1e6:7.1f} us = {100 * overhead / evaluation:5.2f} %")
