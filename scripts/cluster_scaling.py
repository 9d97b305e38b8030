#!/usr/bin/env python3
"""Parallel efficiency of cluster runs, measured on this machine and modelled for large jobs.

Runs the shipped default study (configs/default.yaml, its budget cut to --evaluations, no
refinement: the refinement is serial on rank 0, see the README) in one process on one and two
threads and under mpirun on 1, 2 and 4 ranks of one thread (4 oversubscribed on a 2-core
machine, flat and with node leaders), and on 2 ranks with rank 0 dispatching only
(--rank0-threads 0: one worker evaluates), checks that every run gives the same pareto.csv,
runs classic DE at fixed populations of 256 and 1024 on 2 ranks (rank 0's work between
batches against the batch size), and writes results/cluster/scaling.md: wall times,
efficiency, bytes per design and per generation, and a model of the efficiency at 64, 256
and 1024 ranks from the measured costs.

    scripts/cluster_scaling.py [--evaluations 2000] [--flapir build/flapir]

The model of one generation of N designs, every design taking t:
    T_gen = sigma(N) + B
    E     = (N t / cores of the job) / T_gen
B: the batch, simulated event by event as src/run/cluster.cpp's ChunkDispatcher runs it
(schedule() below): the chunk rule, two chunks in flight per worker, the dispatcher's main
thread as one server taking tau per message, a chunk's round trip lambda + L_net beyond its
evaluation, a further chunk started w after the one before. Arrangements of rank 0:
evaluating on T threads like every rank; dispatching only (its T cores evaluate nothing);
evaluating on T - 1 threads (T > 1), its main thread having the last core, for which lambda,
tau and w are taken from the dispatching run (an assumption: this machine has no core to
spare for it); and, for one-thread ranks, dispatching to node leaders, each only a
dispatcher over its node's other ranks (leader_chunk()).
sigma(N): rank 0's own work per generation outside the batch (DE step, progress line, the
generation handed to the writer; measured at the default study's batch sizes and at fixed
populations of 256 and 1024; the first interval of each run, its one-off setup, left out),
t: the evaluation time of one design, tau: the dispatcher's main-thread time per message
(send, or receive and unpack), lambda: a batch's first chunk's round trip beyond its
evaluation (the polls' delays at the batch's start and end), w: a worker's wait for each
further chunk (which was sent while it evaluated the one before). sigma, t, tau, lambda and w
are measured here (one host: shared memory), the last three for rank 0 evaluating and for
rank 0 dispatching; for a cluster one network round trip L_net per chunk is added (assumed
below).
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
# classic DE at fixed populations (batch sizes) for sigma's growth with N: (population, generations)
SIGMA_POPULATIONS = ((256, 20), (1024, 6))
CORES_PER_NODE = 32  # the model's nodes, for node leaders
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


def plain_chunk(threads, cost):
    """A worker's time for a chunk: whole rounds of its threads."""
    return lambda count: math.ceil(count / threads) * cost


def schedule(n, targets, local_threads, cost, tau, latency, wait):
    """One batch of n designs of `cost` seconds spread by one dispatcher (src/run/cluster.cpp's
    ChunkDispatcher: rank 0's, or a node leader's over its group) over `targets`, a list of
    (threads, the time a chunk of c designs takes there), and its own `local_threads`
    (possibly none), simulated event by event. The dispatcher's main thread is one server that
    does one thing at a time, each taking `tau`: it sends every target its first chunk, then a
    second one while designs remain for every thread, starts its runner on its own chunks,
    then handles each target's results in the order they arrive (a receive) and answers with
    the target's next chunk (a send) while designs remain. A chunk reaches its target
    `latency` / 2 after its send and results reach the dispatcher `latency` / 2 after the
    chunk ends (`latency`: a first chunk's round trip beyond its evaluation, the polls and the
    network); a target whose next chunk is already there starts it `wait` after finishing the
    one before. The chunk rule is the code's: the target's share of the threads of the
    remaining designs, halved, rounded up to whole rounds of its threads. Returns the chunks
    sent and the time the batch ends (the last results handled and the runner done)."""
    total = sum(threads for threads, _ in targets) + local_threads
    remaining, messages = n, 0

    def take(t):
        nonlocal remaining
        if remaining == 0 or t == 0:
            return 0
        share = -(-remaining * t // (2 * total))
        count = min(remaining, -(-share // t) * t)
        remaining -= count
        return count

    clock = 0.0  # the dispatcher's main thread: when it is next free
    events = []  # (time, order, kind, target, count): a chunk arriving at a target or results back
    order = 0

    def send(r, count):
        nonlocal clock, messages, order
        clock += tau
        messages += 1
        heapq.heappush(events, (clock + latency / 2, order, "chunk", r, count))
        order += 1

    for r, (threads, _) in enumerate(targets):
        count = take(threads)
        if count:
            send(r, count)
    for r, (threads, _) in enumerate(targets):  # a second chunk while designs remain for every thread
        if remaining >= total:
            send(r, take(threads))
    free_at = [0.0] * len(targets)  # when each target finishes what it has
    in_hand = [0] * len(targets)  # chunks sent to it and not yet answered
    for _, _, _, r, _ in events:
        in_hand[r] += 1
    runner_end = clock  # the runner takes a chunk whenever its threads are free
    if local_threads:
        heapq.heappush(events, (clock, order, "runner", -1, 0))
        order += 1
    while events:
        at, _, kind, r, count = heapq.heappop(events)
        if kind == "runner":
            count = take(local_threads)
            if count:
                runner_end = at + math.ceil(count / local_threads) * cost
                heapq.heappush(events, (runner_end, order, "runner", -1, 0))
                order += 1
            continue
        if kind == "chunk":  # evaluated after what the target has in hand
            begin = at if free_at[r] <= at else free_at[r] + wait
            free_at[r] = begin + targets[r][1](count)
            heapq.heappush(events, (free_at[r] + latency / 2, order, "results", r, 0))
            order += 1
            continue
        clock = max(clock, at) + tau  # the receive and unpacking
        in_hand[r] -= 1
        if in_hand[r] == 0 or remaining >= total:
            count = take(targets[r][0])
            if count:
                send(r, count)
                in_hand[r] += 1
    return messages, max(clock, runner_end)


def leader_chunk(group_ranks, cost, tau, latency, wait):
    """A node leader's time for a chunk: its own ChunkDispatcher over the other `group_ranks`
    - 1 ranks of its node (one thread each); a one-thread leader only dispatches (its threads
    but one evaluate)."""
    members = [(1, plain_chunk(1, cost))] * (group_ranks - 1)
    memo = {}

    def chunk_time(count):
        if count not in memo:
            memo[count] = schedule(count, members, 0, cost, tau, latency, wait)[1]
        return memo[count]
    return chunk_time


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
    flapir = [str(binary), "optimize"]
    # (key, label, command, cores evaluating); the default study's unless the key says otherwise
    cases = [("one", "1 process, 1 thread", flapir + [str(rf), "--threads", "1"], 1),
             ("one2", "1 process, 2 threads", flapir + [str(rf), "--threads", "2"], 2),
             ("np1", "mpirun -np 1, 1 thread", mpirun + ["-np", "1"] + flapir + [str(rf), "--threads", "1"], 1),
             ("np2", "mpirun -np 2, 1 thread each", mpirun + ["-np", "2"] + flapir + [str(rf), "--threads", "1"], 2),
             ("np4", "mpirun -np 4, 1 thread each (oversubscribed)",
              mpirun + ["-np", "4"] + flapir + [str(rf), "--threads", "1"], 2),
             ("np4lead", "mpirun -np 4, 1 thread each, node leaders (rank 1 leads 2 and 3; oversubscribed)",
              mpirun + ["-np", "4"] + flapir + [str(rf), "--threads", "1", "--node-leaders", "on"], 2),
             ("dispatch", "mpirun -np 2, rank 0 dispatching only, 1 worker of 1 thread",
              mpirun + ["-np", "2"] + flapir + [str(rf), "--threads", "1", "--rank0-threads", "0"], 1)]
    for population, generations in SIGMA_POPULATIONS:  # sigma's growth with the batch size
        path = work / f"run_population{population}.yaml"
        run_file(path, 0, population, generations)
        cases.append((f"pop{population}", f"mpirun -np 2, 1 thread each, classic DE, population {population}, "
                      f"{generations} generations", mpirun + ["-np", "2"] + flapir + [str(path), "--threads", "1"], 2))
    # The cases interleaved, repetition by repetition: this machine's speed drifts by 20 % over
    # minutes, which would otherwise favour the cases measured first.
    repeats = {key: [] for key, _, _, _ in cases}
    for _ in range(args.repetitions):
        for key, label, command, cores in cases:
            run_dir = work / f"run_{key}"
            repeats[key].append(measure(label, command + ["-o", str(run_dir)], run_dir, cores))
            print(f"{label}: {repeats[key][-1]['wall']:.2f} s", file=sys.stderr)
    rows = {}
    for key, runs in repeats.items():
        runs.sort(key=lambda r: r["wall"])
        rows[key] = runs[len(runs) // 2]
        rows[key]["range"] = (runs[0]["wall"], runs[-1]["wall"])
    default_study = [key for key in rows if not key.startswith("pop")]
    identical = all(rows[key]["pareto"] == rows["one"]["pareto"] for key in default_study)
    base = rows["one"]["wall"]
    t = base / rows["one"]["evaluations"]  # one design, one thread (with the serial part: an upper bound)

    def sigma_of(r):  # per generation, leaving out the interval after the first batch (one-off setup)
        return (r["between_s"] - r["first_between_s"]) / (r["batches"] - 2), r["designs"] / r["batches"]
    measured = sorted((sigma_of(rows[key]) for key in ["np2"] + [f"pop{p}" for p, _ in SIGMA_POPULATIONS]),
                      key=lambda p: p[1])
    # the model's sigma never falls with N: each point at least the ones before (run-to-run
    # noise can put a larger batch's below a smaller one's)
    points = [(max(v for v, _ in measured[:i + 1]), n) for i, (_, n) in enumerate(measured)]

    def sigma(n):
        """Linear between the measured batch sizes, and beyond the last by the last segment's
        slope (never below the segment's start)."""
        (v0, n0), (v1, n1) = next(((a, b) for a, b in zip(points, points[1:]) if n <= b[1]), points[-2:])
        return max(min(v0, v1), v0 + (v1 - v0) * (n - n0) / (n1 - n0))
    # tau, lambda and w with rank 0 evaluating and with rank 0 dispatching only
    costs = {run_key: (r["dispatch_s"] / (2 * r["chunks"]), r["first_round_trip_s"], r["wait_s"])
             for run_key, r in (("evaluating", rows["np2"]), ("dispatching", rows["dispatch"]))}
    out = ["# Cluster runs: parallel efficiency, measured and modelled", "",
           f"Generated by `scripts/cluster_scaling.py --evaluations {args.evaluations}` on this 2-core machine "
           f"(Open MPI 4.1, shared memory). The default study (`configs/default.yaml`) with a budget of "
           f"{args.evaluations} evaluations and no refinement. Results identical in every run: "
           f"**{'yes' if identical else 'NO'}** (pareto.csv compared).", "",
           f"Median of {args.repetitions} runs each, the cases interleaved (range in brackets).", "",
           "| run | wall (s) | speed-up | efficiency per core | the run's own clock (s) | efficiency per core by it "
           "| bytes per design | bytes per generation |",
           "|---|---|---|---|---|---|---|---|"]
    for key, r in rows.items():
        per_design = per_gen = "-"
        if "sent" in r:
            total = r["sent"] + r["received"]
            per_design, per_gen = f"{total / r['designs']:.0f}", f"{total / r['batches']:.0f}"
        speedup = efficiency = own = "-"
        if key in default_study:
            speedup = f"{base / r['wall']:.2f}"
            efficiency = f"{100 * base / r['wall'] / r['cores']:.0f} %"
            own = f"{100 * rows['one']['run_wall'] / r['run_wall'] / r['cores']:.0f} %"
        out.append(f"| {r['label']} | {r['wall']:.2f} ({r['range'][0]:.2f}-{r['range'][1]:.2f}) | {speedup} | {efficiency} "
                   f"| {r['run_wall']:.2f} | {own} | {per_design} | {per_gen} |")
    tau_d, latency_d = costs["dispatching"][0], costs["dispatching"][1]
    out += ["", "Efficiency per core: speed-up over one process on one thread, divided by the cores evaluating "
            "(at most 2 here; 1 with rank 0 dispatching, whose core is left out). The run's own clock (fitness.csv's wall_time_s at the last generation) leaves out "
            "the start (mpirun starting the ranks, MPI_Init, reading the run) and the end. Bytes: what rank 0 sent and received (design vectors out; objectives, "
            "constraints, status and timing back).", "",
            "## Model", "",
            f"Measured (2 ranks): t = {1e3 * t:.2f} ms per design; sigma, rank 0's work per generation between "
            "batches (the first interval of each run left out), "
            + ", ".join(f"{1e3 * v:.2f} ms at {n:.0f} designs per batch" for v, n in measured)
            + "; sigma(N) is interpolated linearly between them, each point raised to the largest before it "
            "(never falling with N), and extrapolated by the last segment's slope "
            f"({1e3 * sigma(4096):.2f} ms at 4096). "
            + " ".join(f"Rank 0 {key}: tau = {1e6 * tau:.1f} us of rank 0's main thread per message (wall time), a "
                       f"batch's first chunk's round trip beyond its evaluation lambda = {1e6 * latency:.0f} us (the "
                       f"polls' delays at each end), then w = {1e6 * wait:.0f} us of waiting per further chunk (two "
                       "in flight)." for key, (tau, latency, wait) in costs.items())
            + f" Assumed network round trip between nodes L_net = {1e6 * NETWORK_ROUND_TRIP_S:.0f} us per chunk sent by rank 0. "
            f"Node leaders (nodes of {CORES_PER_NODE} one-thread ranks; rank 0's node: a group of the other "
            f"{CORES_PER_NODE - 1}): rank 0 dispatching only, and every leader too (a one-thread leader evaluates "
            f"on its threads but one: none), with the dispatching lambda ({1e6 * latency_d:.0f} us) and tau "
            f"({1e6 * tau_d:.1f} us) within the node. "
            "Efficiency counts every core of the job, rank 0's included.", "",
            "Each arrangement is shown at its own populations: 34 (the default study's), and one and four designs "
            "per thread that evaluates (N in brackets).", "",
            "| design | ranks x threads | population | rank 0 evaluating: N, chunks sent, efficiency "
            "| rank 0 dispatching only: N, efficiency | rank 0 on T - 1 threads (assumed): N, efficiency "
            "| rank 0 dispatching only, node leaders: N, chunks sent, efficiency |",
            "|---|---|---|---|---|---|---|"]

    def efficiency(n, targets, local_threads, cores, cost, key):
        """The chunks rank 0 sent and the cell: the efficiency, marked (idle threads) when N is
        below the threads evaluating, (met) when every thread is busy and it is >= 90 %."""
        tau, latency, wait = costs[key]
        chunks, batch = schedule(n, targets, local_threads, cost, tau, latency + NETWORK_ROUND_TRIP_S, wait)
        e = n * cost / cores / (sigma(n) + batch)
        idle = n < sum(threads for threads, _ in targets) + local_threads
        text = f"{100 * e:.1f} %" if 0.895 <= e < 0.9 else f"{100 * e:.0f} %"  # never a "90 %" short of it
        return chunks, text + (" (idle threads)" if idle else " (met)" if e >= 0.9 else "")

    for name, cost in (("default", t), ("10 ms", 10e-3)):
        for ranks, threads in LAYOUTS:
            workers = [(threads, plain_chunk(threads, cost))] * (ranks - 1)
            arrangements = [(threads, "evaluating"), (0, "dispatching")] + ([(threads - 1, "dispatching")]
                                                                            if threads > 1 else [])
            leaders = []  # one group per node of one-thread ranks
            if threads == 1 and ranks > CORES_PER_NODE:
                _, lat_d, w_d = costs["dispatching"]
                for node in range(ranks // CORES_PER_NODE):
                    size = CORES_PER_NODE - 1 if node == 0 else CORES_PER_NODE
                    leaders.append((size - 1, leader_chunk(size, cost, tau_d, lat_d, w_d)))
            for label, per_thread in (("34", 0), ("1 per thread", 1), ("4 per thread", 4)):
                cells = []
                for rank0_threads, key in arrangements:
                    n = 34 if per_thread == 0 else per_thread * ((ranks - 1) * threads + rank0_threads)
                    chunks, cell = efficiency(n, workers, rank0_threads, ranks * threads, cost, key)
                    cells.append(f"[{n}] {chunks}, {cell}" if key == "evaluating" else f"[{n}] {cell}")
                cells += ["-"] * (3 - len(cells))
                if leaders:
                    n = 34 if per_thread == 0 else per_thread * sum(t for t, _ in leaders)
                    chunks, cell = efficiency(n, leaders, 0, ranks, cost, "dispatching")
                    cells.append(f"[{n}] {chunks}, {cell}")
                else:
                    cells.append("-")
                out.append(f"| {name} | {ranks} x {threads} | {label} | " + " | ".join(cells) + " |")
    out += ["", "(met): every thread busy (N at least the threads evaluating) and an efficiency of 90 % or more, "
            "the goal."]
    Path(args.output).parent.mkdir(parents=True, exist_ok=True)
    Path(args.output).write_text("\n".join(out) + "\n")
    print("\n".join(out))


if __name__ == "__main__":
    main()
