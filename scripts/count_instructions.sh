#!/usr/bin/env bash
# Instructions per repetition of the solver's benchmark workloads (tests/benchmarks/
# solver_workloads.hpp; README "Speed"): callgrind's count for N repetitions less its count
# for none (loading the design), divided by N. Unlike timings on a shared machine, which move
# by 20-30 % between runs, the counts repeat exactly: the measure for comparing two builds.
# Installs valgrind when missing and builds solver_instructions.
# Usage: scripts/count_instructions.sh [N [WORKLOAD...]]   (default: 5 evaluations or 400 steps
#        of every workload; WORKLOAD: a solver_benchmark name)
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/deps.sh valgrind
scripts/build.sh solver_instructions > /dev/null
n=${1:-}
shift || true
workloads=("$@")
if [ ${#workloads[@]} -eq 0 ]; then
  mapfile -t workloads < <(build/tests/benchmarks/solver_instructions --list)
fi
count() {  # instructions of one run: workload, repetitions
  valgrind --tool=callgrind --callgrind-out-file=/dev/null build/tests/benchmarks/solver_instructions "$1" "$2" 2>&1 \
    | sed -n 's/.*Collected : \([0-9]*\).*/\1/p'
}
printf '%-45s %14s\n' workload instructions
for w in "${workloads[@]}"; do
  reps=${n:-$([[ $w == BM_Step* ]] && echo 400 || echo 5)}
  base=$(count "$w" 0)
  total=$(count "$w" "$reps")
  printf '%-45s %14d\n' "$w" $(( (total - base) / reps ))
done
