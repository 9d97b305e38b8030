#!/usr/bin/python3
"""Pictures of a FlapIR optimisation run for `flapir report` (Debian's python3-matplotlib).

Usage: plot_report.py RUN_DIR REPORT_DIR
Reads RUN_DIR/{fitness.csv, pareto.csv} and REPORT_DIR/data/{plot.json, best_history.csv,
base_history.csv, spanwise.csv}; writes REPORT_DIR/{convergence, pareto (several objectives),
kinematics, loads, spanwise}.png.
"""
import itertools
import json
import math
import os
import sys

from flapir_plotting import plt, read_columns

BEST, BASE = "#1f5f99", "#c2571a"


def label(output):
    """Axis label of a solver output with its unit."""
    units = {"_N": " (N)", "_W": " (W)", "_Nm": " (N m)"}
    for suffix, unit in units.items():
        if output.endswith(suffix):
            return output[: -len(suffix)] + unit
    return output + (" (-)" if output.endswith(("efficiency", "CL", "CT", "CP")) else "")


def convergence(run, meta, out):
    fit = read_columns(os.path.join(run, "fitness.csv"))
    objectives = meta["objectives"]
    n = len(objectives)
    fig, axes = plt.subplots(n + 1, 1, figsize=(8, 2.6 * (n + 1)), sharex=True)
    for ax, o in zip(axes, objectives):
        name = o["output"]
        ax.plot(fit["evaluations"], fit["best:" + name], color=BEST, lw=2,
                label="best (%s)" % o["goal"])
        ax.plot(fit["evaluations"], fit["mean:" + name], color="0.45", lw=1, label="population mean")
        ax.set_ylabel(label(name))
        ax.legend(loc="best", fontsize=9)
    axes[-1].plot(fit["evaluations"], [100 * v for v in fit["feasible_fraction"]], color="#2a8a4a", lw=1.5)
    axes[-1].set_ylabel("feasible (%)")
    axes[-1].set_ylim(-5, 105)
    axes[-1].set_xlabel("evaluations")
    if "hypervolume" in fit:
        twin = axes[-1].twinx()
        twin.plot(fit["evaluations"], fit["hypervolume"], color="#7a3fa0", lw=1.5, ls="--")
        twin.set_ylabel("hypervolume", color="#7a3fa0")
        twin.grid(False)
    axes[0].set_title("Convergence")
    fig.savefig(os.path.join(out, "convergence.png"))
    plt.close(fig)


def pareto(run, meta, out):
    names = [o["output"] for o in meta["objectives"]]
    if len(names) < 2:
        return
    front = read_columns(os.path.join(run, "pareto.csv"))
    pairs = list(itertools.combinations(range(len(names)), 2))
    cols = min(3, len(pairs))
    rows = (len(pairs) + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(4.6 * cols, 4.0 * rows), squeeze=False)
    point = meta["point"]
    for ax, (i, j) in zip(axes.flat, pairs):
        x, y = front[names[i]], front[names[j]]
        ax.scatter(x, y, s=18, color=BEST, alpha=0.75, label="non-dominated designs")
        ax.scatter([x[point]], [y[point]], s=140, facecolors="none", edgecolors="#d62728", lw=2,
                   label="reported design")
        ax.set_xlabel(label(names[i]) + " [%s]" % meta["objectives"][i]["goal"])
        ax.set_ylabel(label(names[j]) + " [%s]" % meta["objectives"][j]["goal"])
        ax.legend(loc="best", fontsize=8)
    for ax in list(axes.flat)[len(pairs):]:
        ax.set_visible(False)
    fig.suptitle("Pareto front (%d designs)" % len(front[names[0]]))
    fig.savefig(os.path.join(out, "pareto.png"))
    plt.close(fig)


def last_cycle(history):
    phase = history["phase"]
    start = max(i for i in range(len(phase)) if i == 0 or phase[i] < phase[i - 1])
    return {k: v[start:] for k, v in history.items()}


def kinematics_and_loads(data, meta, out):
    best = last_cycle(read_columns(os.path.join(data, "best_history.csv")))
    base = last_cycle(read_columns(os.path.join(data, "base_history.csv")))
    wing = meta["wing"]
    angles = [("flap_deg", "flap"), ("sweep_deg", "sweep"), ("pitch_root_deg", "root pitch"),
              ("pitch_tip_deg", "tip pitch (root pitch + twist)")]
    fig, axes = plt.subplots(2, 2, figsize=(10, 6), sharex=True)
    for ax, (col, title) in zip(axes.flat, angles):
        ax.plot(best["phase"], best[wing + "." + col], color=BEST, lw=2, label="reported design")
        ax.plot(base["phase"], base[wing + "." + col], color=BASE, lw=1.2, ls="--", label="base design")
        ax.set_title(title)
        ax.set_ylabel("deg")
    for ax in axes[-1]:
        ax.set_xlabel("phase (fraction of a cycle)")
    axes[0][0].legend(fontsize=8)
    fig.suptitle("Kinematics over one cycle (%s)" % wing)
    fig.savefig(os.path.join(out, "kinematics.png"))
    plt.close(fig)

    fig, axes = plt.subplots(3, 1, figsize=(8, 8), sharex=True)
    units = {"lift_N": "N", "thrust_N": "N", "power_W": "W"}
    for ax, col, title in zip(axes, ["lift_N", "thrust_N", "power_W"], ["lift", "thrust", "power"]):
        ax.plot(best["phase"], best[col], color=BEST, lw=2, label="reported design")
        ax.plot(base["phase"], base[col], color=BASE, lw=1.2, ls="--", label="base design")
        ax.axhline(0.0, color="0.3", lw=0.6)
        # Constraint bounds on this quantity (its mean or its extremes), dashed.
        bounds = [c for c in meta.get("constraints", [])
                  if c["output"].split(".")[-1].replace("_max", "").replace("_min", "") == col]
        for c in bounds:
            ax.axhline(c["bound"], color="tab:red", lw=1.0, ls=(0, (4, 3)),
                       label="constraint %s %s %.4g %s" % (c["output"], ">=" if c["min"] else "<=",
                                                           c["bound"], units[col]))
        ax.set_ylabel(label(col))
        # The means are the summaries' (the averaged cycles), not re-averaged plotted points.
        ax.set_title(title + " (mean: %.4g %s reported, %.4g %s base)"
                     % (meta["best_means"][col], units[col], meta["base_means"][col], units[col]),
                     fontsize=10)
        if bounds:
            ax.legend(fontsize=7, loc="best")
    axes[0].legend(fontsize=8)
    axes[-1].set_xlabel("phase (fraction of a cycle)")
    fig.savefig(os.path.join(out, "loads.png"))
    plt.close(fig)


def spanwise(data, meta, out):
    s = read_columns(os.path.join(data, "spanwise.csv"))
    fig, ax = plt.subplots(figsize=(8, 4.2))
    ax.plot(s["r_m"], s["best_downstroke_N_per_m"], color=BEST, lw=2, label="reported, mid-downstroke")
    ax.plot(s["r_m"], s["best_upstroke_N_per_m"], color=BEST, lw=1.5, ls=":", label="reported, mid-upstroke")
    if not all(math.isnan(v) for v in s["base_downstroke_N_per_m"]):
        ax.plot(s["r_m"], s["base_downstroke_N_per_m"], color=BASE, lw=1.5, ls="--", label="base, mid-downstroke")
        ax.plot(s["r_m"], s["base_upstroke_N_per_m"], color=BASE, lw=1.2, ls="-.", label="base, mid-upstroke")
    ax.axhline(0.0, color="0.3", lw=0.6)
    ax.set_xlabel("distance from the wing root r (m)")
    ax.set_ylabel("lift per unit span (N/m)")
    ax.set_title("Spanwise lift, right wing")
    ax.legend(fontsize=8)
    fig.savefig(os.path.join(out, "spanwise.png"))
    plt.close(fig)


def main():
    run, out = sys.argv[1], sys.argv[2]
    data = os.path.join(out, "data")
    with open(os.path.join(data, "plot.json")) as f:
        meta = json.load(f)
    convergence(run, meta, out)
    pareto(run, meta, out)
    kinematics_and_loads(data, meta, out)
    spanwise(data, meta, out)


if __name__ == "__main__":
    main()
