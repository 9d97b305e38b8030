#!/usr/bin/env python3
"""Example: sweep one design variable with the Python module and plot the loads.

Usage: PYTHONPATH=build/python /usr/bin/python3 scripts/python_sweep.py
           [--design configs/default_design.yaml] [--path frequency_hz] [--from 3] [--to 10]
           [--points 15] [--out results/python_sweep]

Simulates the design at each value of the field at --path (any design-variable path of a run
file), in parallel threads (the solver releases the GIL), and writes sweep.csv (the value and
mean lift, thrust, power, propulsive efficiency) and sweep.png.
"""

import argparse
import csv
import os
from concurrent.futures import ThreadPoolExecutor

import numpy as np

import flapir

here = os.path.dirname(os.path.abspath(__file__))
parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--design", default=os.path.join(here, "..", "configs", "default_design.yaml"))
parser.add_argument("--path", default="frequency_hz", help="the design field swept")
parser.add_argument("--from", dest="start", type=float, default=3.0)
parser.add_argument("--to", dest="stop", type=float, default=10.0)
parser.add_argument("--points", type=int, default=15)
parser.add_argument("--out", default="results/python_sweep")
args = parser.parse_args()

base = flapir.load_design(args.design)
values = np.linspace(args.start, args.stop, args.points)
outputs = ["mean.lift_N", "mean.thrust_N", "mean.power_W", "propulsive_efficiency"]


def run(value):
    sim = flapir.simulate(base.with_values({args.path: float(value)}), as_frame=False)
    return [sim.summary[name] for name in outputs]


with ThreadPoolExecutor(max_workers=os.cpu_count()) as pool:
    rows = list(pool.map(run, values))

os.makedirs(args.out, exist_ok=True)
with open(os.path.join(args.out, "sweep.csv"), "w", newline="") as f:
    writer = csv.writer(f)
    writer.writerow([args.path, *outputs])
    writer.writerows([value, *row] for value, row in zip(values, rows))

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

table = np.array(rows)
fig, axes = plt.subplots(1, 3, figsize=(12, 3.6), constrained_layout=True)
axes[0].plot(values, table[:, 0], "o-", label="lift")
axes[0].plot(values, table[:, 1], "s-", label="thrust")
axes[0].set_ylabel("mean force (N)")
axes[0].legend()
axes[1].plot(values, table[:, 2], "o-", color="C3")
axes[1].set_ylabel("mean aerodynamic power (W)")
axes[2].plot(values, table[:, 3], "o-", color="C2")
axes[2].set_ylabel("propulsive efficiency T V / P")
for ax in axes:
    ax.set_xlabel(args.path)
    ax.grid(alpha=0.3)
fig.suptitle(f"{os.path.basename(args.design)}: sweep of {args.path}")
fig.savefig(os.path.join(args.out, "sweep.png"), dpi=120)
print(f"wrote {args.out}/sweep.csv and sweep.png ({args.points} designs)")
