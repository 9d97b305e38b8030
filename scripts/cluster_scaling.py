#!/usr/bin/env python3
"""Parallel efficiency of cluster runs, measured on this machine and modelled for large jobs.

Runs the shipped default study (configs/default.yaml, its budget cut to --evaluations, no
refinement: the refinement is serial on rank 0, see the README) in one process on one and two
threads and under mpirun on 1, 2 and 4 ranks of one thread (4 oversubscribed on a 2-core
machine), and on 2 ranks with rank 0 dispatching only (--rank0-threads 0: one worker
evaluates), checks that every run gives the same pareto.csv, and writes
results/cluster/scaling.md: wall times, efficiency, bytes per design and per generation, and
a model of the efficiency at 64, 256 and 1024 ranks from the measured costs.

    scripts/cluster_scaling.py [--evaluations 2000] [--flapir build/flapir]

The model of one generation of N designs on R ranks of T threads, every design taking t:
    T_gen = sigma(N) + M + (lambda + L_net) + 2 C tau
    E     = (N t / (R T)) / T_gen
in three arrangements of rank 0: evaluating on T threads like every rank; dispatching only
(its T cores evaluate nothing); evaluating on T - 1 threads (T > 1), its main thread having
the last core, for which lambda, tau and w are taken from the dispatching run (an assumption:
this machine has no core to spare for it).
M: the batch's makespan, simulated as src/run/cluster.cpp spreads it (schedule() below: the
chunk rule, two chunks in flight per worker, a chunk taking ceil(size / T) t plus w), C: the
chunks sent to workers.
sigma(N): rank 0's own work per generation outside the batch (DE step, logs, checkpoint;
measured at the default study's batch sizes and at a fixed population of 256), t: the
evaluation time of one design, tau: rank 0's CPU time per message (send, or receive and unpack),
lambda: a batch's first chunk's round trip beyond its evaluation (the polls' delays at the
batch's start and end), w: a worker's wait for each further chunk (which was sent while it
evaluated the one before: the network round trip is hidden while a chunk lasts longer than it).
sigma, t, tau, lambda and w are measured here (one host: shared memory), the last three for
rank 0 evaluating and for rank 0 dispatching; for a cluster one network round trip L_net per
batch is added (assumed below).
"""
import argparse
import heapq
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
LARGE_POPULATION = 256  # the second study's batch size, for sigma's growth with N
# (ranks, threads per rank) of the model: one thread per rank, and nodes of 32 cores
LAYOUTS = ((64, 1), (256, 1), (1024, 1), (8, 32), (32, 32))


def run_file(path, evaluations, population=0, generations=0):
    """The default study with `evaluations` and no refinement; with `population`, classic DE
    with that fixed population for `generations` instead (every batch `population` designs)."""
    text = (ROOT / "configs/default.yaml").read_text()
    text = text.replace("design: default_design.yaml", f"design: {ROOT / 'configs/default_design.yaml'}")
    text = re.sub(r"max_evaluations: 10050", f"max_evaluations: {evaluations}", text)
    text = re.sub(r"(refinement:.*\n\s+enabled:) true", r"\1 false", text)
    assert f"max_evaluations: {evaluations}" in text and "enabled: false" in text
    if population:
        text = re.sub(r"algorithm: lshade ", f"algorithm: classic\n  population: {population}\n"
                      f"  generations: {generations}\n ", text)
        text = text.replace(f"max_evaluations: {evaluations}", "max_evaluations: 0")
        assert "algorithm: classic" in text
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
                      r"chunks\); rank 0 sent (\d+) and received (\d+) bytes .*; ([\d.]+) s between batches \(([\d.]+) s of it after "
                      r"the first batch\); "
                      r"batches ([\d.]+) s, of which "
                      r"dispatching ([\d.]+) s; ([\d.]+) us per first chunk's round trip "
                      r"beyond its evaluations, then ([\d.]+) us of waiting per chunk", done.stderr)
    fitness = (run_dir / "fitness.csv").read_text().splitlines()
    run_wall = float(fitness[-1].split(",")[fitness[0].split(",").index("wall_time_s")])
    row = {"label": label, "wall": wall, "run_wall": run_wall, "evaluations": evaluations, "cores": cores,
           "pareto": (run_dir / "pareto.csv").read_text()}
    if stats:
        keys = ["designs", "batches", "ranks", "remote", "chunks", "sent", "received"]
        row.update({k: int(v) for k, v in zip(keys, stats.groups()[:7])})
        row["between_s"], row["first_between_s"], row["batch_s"], row["dispatch_s"] = (
            float(stats.group(i)) for i in (8, 9, 10, 11))
        row["first_round_trip_s"], row["wait_s"] = 1e-6 * float(stats.group(12)), 1e-6 * float(stats.group(13))
    return row


def schedule(n, ranks, threads, cost, rank0_threads, tau, latency, wait):
    """One batch of n designs of `cost` seconds on `ranks` ranks of `threads` threads (rank 0:
    `rank0_threads`, possibly none), simulated event by event as src/run/cluster.cpp runs it.
    Rank 0's main thread is one server that does one thing at a time, each taking `tau`:
    it sends every worker its first chunk, then a second one while designs remain for every
    thread, starts its runner on its own chunks, then handles each worker's results in the
    order they arrive (a receive) and answers with the worker's next chunk (a send) while
    designs remain. A chunk reaches its worker `latency` / 2 after its send and results
    reach rank 0 `latency` / 2 after the chunk ends (`latency`: a first chunk's round trip
    beyond its evaluation, the polls and the network); a worker whose next chunk is already
    there starts it `wait` after finishing the one before. The chunk rule is the code's:
    the rank's share of the threads of the remaining designs, halved, rounded up to whole
    rounds of its threads. Returns the chunks sent to workers and the time the batch ends
    (the last results handled and rank 0's runner done)."""
    total, remaining, messages = (ranks - 1) * threads + rank0_threads, n, 0

    def take(t):
        nonlocal remaining
        if remaining == 0 or t == 0:
            return 0
        share = -(-remaining * t // (2 * total))
        count = min(remaining, -(-share // t) * t)
        remaining -= count
        return count

    clock = 0.0  # rank 0's main thread: when it is next free
    events = []  # (time, order, kind, rank, count): a chunk arriving at a worker or results at rank 0
    order = 0

    def send(r, count):
        nonlocal clock, messages, order
        clock += tau
        messages += 1
        heapq.heappush(events, (clock + latency / 2, order, "chunk", r, count))
        order += 1

    for r in range(1, ranks):
        count = take(threads)
        if count:
            send(r, count)
    for r in range(1, ranks):  # a second chunk in flight while designs remain for every thread
        if remaining >= total:
            send(r, take(threads))
    free_at = {r: 0.0 for r in range(1, ranks)}  # when each worker finishes what it has
    in_hand = {r: 0 for r in range(1, ranks)}  # chunks sent to it and not yet answered
    for _, _, _, r, _ in events:
        in_hand[r] += 1
    runner_end = clock  # rank 0's runner takes a chunk whenever its threads are free
    if rank0_threads:
        heapq.heappush(events, (clock, order, "runner", 0, 0))
        order += 1
    while events:
        at, _, kind, r, count = heapq.heappop(events)
        if kind == "runner":
            count = take(rank0_threads)
            if count:
                runner_end = at + math.ceil(count / rank0_threads) * cost
                heapq.heappush(events, (runner_end, order, "runner", 0, 0))
                order += 1
            continue
        if kind == "chunk":  # evaluated after what the worker has in hand
            begin = at if free_at[r] <= at else free_at[r] + wait
            free_at[r] = begin + math.ceil(count / threads) * cost
            heapq.heappush(events, (free_at[r] + latency / 2, order, "results", r, 0))
            order += 1
            continue
        clock = max(clock, at) + tau  # the receive and unpacking
        in_hand[r] -= 1
        if in_hand[r] == 0 or remaining >= total:
            count = take(threads)
            if count:
                send(r, count)
                in_hand[r] += 1
    return messages, max(clock, runner_end)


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
    large = work / "run_population.yaml"  # sigma's growth with the population
    run_file(large, 0, LARGE_POPULATION, 20)
    mpirun = ["mpirun", "--oversubscribe"]
    cases = [("1 process, 1 thread", [str(binary), "optimize", str(rf), "--threads", "1"], 1),
             ("1 process, 2 threads", [str(binary), "optimize", str(rf), "--threads", "2"], 2),
             ("mpirun -np 1, 1 thread", mpirun + ["-np", "1", str(binary), "optimize", str(rf), "--threads", "1"], 1),
             ("mpirun -np 2, 1 thread each", mpirun + ["-np", "2", str(binary), "optimize", str(rf), "--threads", "1"], 2),
             ("mpirun -np 4, 1 thread each (oversubscribed)",
              mpirun + ["-np", "4", str(binary), "optimize", str(rf), "--threads", "1"], 2),
             (f"mpirun -np 2, 1 thread each, classic DE, population {LARGE_POPULATION}, 20 generations",
              mpirun + ["-np", "2", str(binary), "optimize", str(large), "--threads", "1"], 2),
             ("mpirun -np 2, rank 0 dispatching only, 1 worker of 1 thread",
              mpirun + ["-np", "2", str(binary), "optimize", str(rf), "--threads", "1", "--rank0-threads", "0"], 1)]
    # The cases interleaved, repetition by repetition: this machine's speed drifts by 20 % over
    # minutes, which would otherwise favour the cases measured first.
    repeats = [[] for _ in cases]
    for _ in range(args.repetitions):
        for i, (label, command, cores) in enumerate(cases):
            run_dir = work / f"run{i}"
            repeats[i].append(measure(label, command + ["-o", str(run_dir)], run_dir, cores))
            print(f"{label}: {repeats[i][-1]['wall']:.2f} s", file=sys.stderr)
    rows = []
    for runs in repeats:
        runs.sort(key=lambda r: r["wall"])
        rows.append(runs[len(runs) // 2])
        rows[-1]["range"] = (runs[0]["wall"], runs[-1]["wall"])
    default_study = [0, 1, 2, 3, 4, 6]  # the rows of the default study (5: the population-256 one)
    identical = all(rows[i]["pareto"] == rows[0]["pareto"] for i in default_study)
    base = rows[0]["wall"]
    t = base / rows[0]["evaluations"]  # one design, one thread (with the serial part: an upper bound)
    two = rows[3]
    # per generation, leaving out the interval after the first batch (the session's one-off setup)
    sigma = (two["between_s"] - two["first_between_s"]) / (two["batches"] - 2)
    big = rows[5]
    sigma_big = (big["between_s"] - big["first_between_s"]) / (big["batches"] - 2)
    # sigma(N) = sigma_0 + sigma_1 N through the two runs' mean batch sizes
    n_small, n_big = two["designs"] / two["batches"], big["designs"] / big["batches"]
    sigma_1 = max(0.0, (sigma_big - sigma) / (n_big - n_small))
    sigma_0 = max(0.0, sigma - sigma_1 * n_small)
    dispatching = rows[6]
    # tau, lambda and w with rank 0 evaluating and with rank 0 dispatching only
    costs = {run_key: (r["dispatch_s"] / (2 * r["chunks"]), r["first_round_trip_s"], r["wait_s"])
             for run_key, r in (("evaluating", two), ("dispatching", dispatching))}
    out = ["# Cluster runs: parallel efficiency, measured and modelled", "",
           f"Generated by `scripts/cluster_scaling.py --evaluations {args.evaluations}` on this 2-core machine "
           f"(Open MPI 4.1, shared memory). The default study (`configs/default.yaml`) with a budget of "
           f"{args.evaluations} evaluations and no refinement. Results identical in every run: "
           f"**{'yes' if identical else 'NO'}** (pareto.csv compared).", "",
           f"Median of {args.repetitions} runs each, the cases interleaved (range in brackets).", "",
           "| run | wall (s) | speed-up | efficiency per core | the run's own clock (s) | efficiency per core by it "
           "| bytes per design | bytes per generation |",
           "|---|---|---|---|---|---|---|---|"]
    for i, r in enumerate(rows):
        per_design = per_gen = "-"
        if "sent" in r:
            total = r["sent"] + r["received"]
            per_design, per_gen = f"{total / r['designs']:.0f}", f"{total / r['batches']:.0f}"
        speedup = efficiency = own = "-"
        if i in default_study:
            speedup = f"{base / r['wall']:.2f}"
            efficiency = f"{100 * base / r['wall'] / r['cores']:.0f} %"
            own = f"{100 * rows[0]['run_wall'] / r['run_wall'] / r['cores']:.0f} %"
        out.append(f"| {r['label']} | {r['wall']:.2f} ({r['range'][0]:.2f}-{r['range'][1]:.2f}) | {speedup} | {efficiency} "
                   f"| {r['run_wall']:.2f} | {own} | {per_design} | {per_gen} |")
    out += ["", "Efficiency per core: speed-up over one process on one thread, divided by the cores evaluating "
            "(at most 2 here; 1 with rank 0 dispatching, whose core is left out). The run's own clock (fitness.csv's wall_time_s at the last generation) leaves out "
            "the start (mpirun starting the ranks, MPI_Init, reading the run) and the end. Bytes: what rank 0 sent and received (design vectors out; objectives, "
            "constraints, status and timing back).", "",
            "## Model", "",
            f"Measured (2 ranks): t = {1e3 * t:.2f} ms per design; sigma = {1e3 * sigma:.2f} ms per generation "
            f"at {n_small:.1f} designs per batch and {1e3 * sigma_big:.2f} ms at {n_big:.0f}, so sigma(N) = "
            f"{1e3 * sigma_0:.2f} ms + {1e6 * sigma_1:.2f} us x N. "
            + " ".join(f"Rank 0 {key}: tau = {1e6 * tau:.1f} us of rank 0's CPU time per message, a batch's first "
                       f"chunk's round trip beyond its evaluation lambda = {1e6 * latency:.0f} us (the polls' delays at "
                       f"each end), then w = {1e6 * wait:.0f} us of waiting per further chunk (two in flight)."
                       for key, (tau, latency, wait) in costs.items())
            + f" Assumed network round trip between nodes L_net = {1e6 * NETWORK_ROUND_TRIP_S:.0f} us per batch. "
            "Efficiency counts every core of the job, rank 0's included.", "",
            "Each arrangement is shown at its own populations: 34 (the default study's), and one and four designs "
            "per thread that evaluates (N in brackets).", "",
            "| design | ranks x threads | population | rank 0 evaluating: N, chunks sent, efficiency "
            "| rank 0 dispatching only: N, efficiency | rank 0 on T - 1 threads (assumed): N, efficiency |",
            "|---|---|---|---|---|---|"]

    def efficiency(n, ranks, threads, cost, rank0_threads, key):
        """The chunks sent and the cell: the efficiency, marked (idle threads) when N is below
        the threads evaluating, (met) when every thread is busy and it is >= 90 %."""
        tau, latency, wait = costs[key]
        chunks, batch = schedule(n, ranks, threads, cost, rank0_threads, tau, latency + NETWORK_ROUND_TRIP_S, wait)
        t_gen = sigma_0 + sigma_1 * n + batch
        e = n * cost / (ranks * threads) / t_gen
        idle = n < (ranks - 1) * threads + rank0_threads
        return chunks, f"{100 * e:.0f} %" + (" (idle threads)" if idle else " (met)" if e >= 0.9 else "")

    for name, cost in (("default", t), ("10 ms", 10e-3)):
        for ranks, threads in LAYOUTS:
            arrangements = [(threads, "evaluating"), (0, "dispatching")] + ([(threads - 1, "dispatching")]
                                                                            if threads > 1 else [])
            for label, per_thread in (("34", 0), ("1 per thread", 1), ("4 per thread", 4)):
                cells = []
                for rank0_threads, key in arrangements:
                    n = 34 if per_thread == 0 else per_thread * ((ranks - 1) * threads + rank0_threads)
                    chunks, cell = efficiency(n, ranks, threads, cost, rank0_threads, key)
                    cells.append(f"[{n}] {chunks}, {cell}" if key == "evaluating" else f"[{n}] {cell}")
                cells += ["-"] * (3 - len(cells))
                out.append(f"| {name} | {ranks} x {threads} | {label} | " + " | ".join(cells) + " |")
    out += ["", "(met): every thread busy (N at least the threads evaluating) and an efficiency of 90 % or more, "
            "the goal."]
    Path(args.output).parent.mkdir(parents=True, exist_ok=True)
    Path(args.output).write_text("\n".join(out) + "\n")
    print("\n".join(out))


if __name__ == "__main__":
    main()
