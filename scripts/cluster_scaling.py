#!/usr/bin/env python3
"""Parallel efficiency of cluster runs, measured on this machine and modelled for large jobs.

Runs the shipped default study (configs/default.yaml, its budget cut to --evaluations, no
refinement: the refinement is serial on rank 0, see the README) in one process on one and two
threads and under mpirun on 1, 2 and 4 ranks of one thread (4 oversubscribed on a 2-core
machine), checks that every run gives the same pareto.csv, and writes
results/cluster/scaling.md: wall times, efficiency, bytes per design and per generation, and
a model of the efficiency at 64, 256 and 1024 ranks from the measured costs.

    scripts/cluster_scaling.py [--evaluations 2000] [--flapir build/flapir]

The model of one generation of N designs on R ranks of T threads (guided self-scheduling as
src/run/cluster.cpp does it, every rank equally fast, two chunks in flight per worker):
    T_gen = sigma + t * ceil(N / (R T)) + (lambda + L_net) + (c_rank - 1) * w + 2 C tau
    E     = (N t / (R T)) / T_gen
sigma: rank 0's own work per generation outside the batch (DE step, logs, checkpoint), t: the
evaluation time of one design, C: chunks per batch and c_rank: the most chunks one rank takes
(from the scheduling rule), tau: rank 0's CPU time per message (send, or receive and unpack),
lambda: a batch's first chunk's round trip beyond its evaluation (the polls' delays at the
batch's start and end), w: a worker's wait for each further chunk (which was sent while it
evaluated the one before: the network round trip is hidden while a chunk lasts longer than it).
sigma, t, tau, lambda and w are measured here (one host: shared memory); for a cluster one
network round trip L_net per batch is added (assumed below).
"""
import argparse
import math
import os
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
NETWORK_ROUND_TRIP_S = 20e-6  # assumed inter-node round trip of a small message (Ethernet/IB: 2-50 us)


def run_file(path, evaluations):
    text = (ROOT / "configs/default.yaml").read_text()
    text = text.replace("design: default_design.yaml", f"design: {ROOT / 'configs/default_design.yaml'}")
    text = re.sub(r"max_evaluations: 10050", f"max_evaluations: {evaluations}", text)
    text = re.sub(r"(refinement:.*\n\s+enabled:) true", r"\1 false", text)
    assert f"max_evaluations: {evaluations}" in text and "enabled: false" in text
    path.write_text(text)


def measure(label, command, run_dir, cores):
    shutil.rmtree(run_dir, ignore_errors=True)
    started = time.perf_counter()
    done = subprocess.run(command, capture_output=True, text=True,
                          env={**os.environ, "OMPI_ALLOW_RUN_AS_ROOT": "1", "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM": "1"})
    wall = time.perf_counter() - started
    if done.returncode != 0:
        sys.exit(f"{label} failed ({done.returncode}):\n{done.stderr[-2000:]}")
    status = (run_dir / "status.yaml").read_text()
    evaluations = int(re.search(r"\bevaluations: (\d+)", status).group(1))
    stats = re.search(r"cluster: (\d+) designs in (\d+) batches over (\d+) ranks \((\d+) by the workers, in (\d+) "
                      r"chunks\); rank 0 sent (\d+) and received (\d+) bytes .*batches ([\d.]+) s, of which "
                      r"dispatching ([\d.]+) s \(([\d.]+) s of CPU\); ([\d.]+) us per first chunk's round trip "
                      r"beyond its evaluations, then ([\d.]+) us of waiting per chunk", done.stderr)
    fitness = (run_dir / "fitness.csv").read_text().splitlines()
    run_wall = float(fitness[-1].split(",")[fitness[0].split(",").index("wall_time_s")])
    row = {"label": label, "wall": wall, "run_wall": run_wall, "evaluations": evaluations, "cores": cores,
           "pareto": (run_dir / "pareto.csv").read_text()}
    if stats:
        keys = ["designs", "batches", "ranks", "remote", "chunks", "sent", "received"]
        row.update({k: int(v) for k, v in zip(keys, stats.groups()[:7])})
        row["batch_s"], row["dispatch_s"], row["dispatch_cpu_s"] = (float(stats.group(i)) for i in (8, 9, 10))
        row["first_round_trip_s"], row["wait_s"] = 1e-6 * float(stats.group(11)), 1e-6 * float(stats.group(12))
    return row


def guided_chunks(n, ranks, threads=1):
    """Chunks per batch and the most one rank takes, by cluster.cpp's rule, ranks taking in turn."""
    total = ranks * threads
    remaining, chunks, per_rank, r = n, 0, [0] * ranks, 0
    while remaining > 0:
        share = -(-remaining * threads // (2 * total))
        count = min(remaining, max(1, share))
        remaining -= count
        chunks += 1
        per_rank[r] += 1
        r = (r + 1) % ranks
    return chunks, max(per_rank)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--evaluations", type=int, default=2000)
    parser.add_argument("--repetitions", type=int, default=3, help="runs of each case; the median is reported")
    parser.add_argument("--flapir", default=str(ROOT / "build/flapir"))
    parser.add_argument("--output", default=str(ROOT / "results/cluster/scaling.md"))
    args = parser.parse_args()
    work = Path("/tmp/flapir_cluster_scaling")
    work.mkdir(parents=True, exist_ok=True)
    binary = work / "flapir"  # a copy: a rebuild during the measurement does not change it
    shutil.copy(args.flapir, binary)
    rf = work / "run.yaml"
    run_file(rf, args.evaluations)
    mpirun = ["mpirun", "--oversubscribe"]
    cases = [("1 process, 1 thread", [str(binary), "optimize", str(rf), "--threads", "1"], 1),
             ("1 process, 2 threads", [str(binary), "optimize", str(rf), "--threads", "2"], 2),
             ("mpirun -np 1, 1 thread", mpirun + ["-np", "1", str(binary), "optimize", str(rf), "--threads", "1"], 1),
             ("mpirun -np 2, 1 thread each", mpirun + ["-np", "2", str(binary), "optimize", str(rf), "--threads", "1"], 2),
             ("mpirun -np 4, 1 thread each (oversubscribed)",
              mpirun + ["-np", "4", str(binary), "optimize", str(rf), "--threads", "1"], 2)]
    rows = []
    for i, (label, command, cores) in enumerate(cases):
        run_dir = work / f"run{i}"
        repeats = sorted((measure(label, command + ["-o", str(run_dir)], run_dir, cores)
                          for _ in range(args.repetitions)), key=lambda r: r["wall"])
        rows.append(repeats[len(repeats) // 2])
        rows[-1]["range"] = (repeats[0]["wall"], repeats[-1]["wall"])
        print(f"{label}: {rows[-1]['wall']:.2f} s", file=sys.stderr)
    identical = all(r["pareto"] == rows[0]["pareto"] for r in rows)
    base = rows[0]["wall"]
    t = base / rows[0]["evaluations"]  # one design, one thread (with the serial part: an upper bound)
    two = rows[3]
    sigma = (two["run_wall"] - two["batch_s"]) / two["batches"]  # the run's own clock: no start-up
    tau = two["dispatch_cpu_s"] / (2 * two["chunks"])
    latency, wait = two["first_round_trip_s"], two["wait_s"]
    out = ["# Cluster runs: parallel efficiency, measured and modelled", "",
           f"Generated by `scripts/cluster_scaling.py --evaluations {args.evaluations}` on this 2-core machine "
           f"(Open MPI 4.1, shared memory). The default study (`configs/default.yaml`) with a budget of "
           f"{args.evaluations} evaluations and no refinement. Results identical in every run: "
           f"**{'yes' if identical else 'NO'}** (pareto.csv compared).", "",
           f"Median of {args.repetitions} runs each (range in brackets).", "",
           "| run | wall (s) | speed-up | efficiency per core | the run's own clock (s) | efficiency per core by it "
           "| bytes per design | bytes per generation |",
           "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        speedup = base / r["wall"]
        per_design = per_gen = "-"
        if "sent" in r:
            total = r["sent"] + r["received"]
            per_design, per_gen = f"{total / r['designs']:.0f}", f"{total / r['batches']:.0f}"
        own = rows[0]["run_wall"] / r["run_wall"] / r["cores"]
        out.append(f"| {r['label']} | {r['wall']:.2f} ({r['range'][0]:.2f}-{r['range'][1]:.2f}) | {speedup:.2f} | {100 * speedup / r['cores']:.0f} % "
                   f"| {r['run_wall']:.2f} | {100 * own:.0f} % | {per_design} | {per_gen} |")
    out += ["", "Efficiency per core: speed-up over one process on one thread, divided by the cores used "
            "(at most 2 here). The run's own clock (fitness.csv's wall_time_s at the last generation) leaves out "
            "the start (mpirun starting the ranks, MPI_Init, reading the run) and the end. Bytes: what rank 0 sent and received (design vectors out; objectives, "
            "constraints, status and timing back).", "",
            "## Model", "",
            f"Measured (2 ranks): t = {1e3 * t:.2f} ms per design, sigma = {1e3 * sigma:.2f} ms per generation, "
            f"tau = {1e6 * tau:.1f} us of rank 0's CPU time per message "
            f"({1e6 * two['dispatch_s'] / (2 * two['chunks']):.1f} us of wall time, preemption included), "
            f"a batch's first chunk's round trip beyond its evaluation lambda = {1e6 * latency:.0f} us (the polls' "
            f"delays: sleeps of up to 200 us at each end), then w = {1e6 * wait:.0f} us of waiting per further chunk "
            f"(two in flight); assumed network round trip between nodes L_net = {1e6 * NETWORK_ROUND_TRIP_S:.0f} us "
            f"per batch.", "",
            "| design | ranks (1 thread each) | population N | chunks per batch | efficiency |", "|---|---|---|---|---|"]
    for name, cost in (("default", t), ("10 ms", 10e-3)):
        for ranks in (64, 256, 1024):
            for n in sorted({34, ranks, 4 * ranks}):
                chunks, per_rank = guided_chunks(n, ranks)
                t_gen = (sigma + cost * math.ceil(n / ranks) + latency + NETWORK_ROUND_TRIP_S + (per_rank - 1) * wait
                         + 2 * chunks * tau)
                e = n * cost / ranks / t_gen
                busy = (" (N < ranks: idle ranks)" if n < ranks
                        else " (goal >= 90 %: met)" if e >= 0.9 else " (goal >= 90 %: not met)")
                out.append(f"| {name} | {ranks} | {n} | {chunks} | {100 * e:.0f} %{busy} |")
    Path(args.output).parent.mkdir(parents=True, exist_ok=True)
    Path(args.output).write_text("\n".join(out) + "\n")
    print("\n".join(out))


if __name__ == "__main__":
    main()
