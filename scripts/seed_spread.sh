#!/usr/bin/env bash
# How far a run's answer depends on its seed: runs RUN_FILE (default configs/default.yaml) with
# seeds 1..N (default 5) into a temporary directory and prints each seed's final best objective
# (after the refinement, from status.yaml) and the spread, (max - min) / median, in percent
# (README, "Optimising"). One objective only. About 15 s per seed for the default run on 2 cores.
# Usage: scripts/seed_spread.sh [N [RUN_FILE]]
set -euo pipefail
cd "$(dirname "$0")/.."
seeds=${1:-5}
run_file=$(realpath "${2:-configs/default.yaml}")
scripts/build.sh flapir > /dev/null
work=$(mktemp -d)
trap 'rm -rf "$work" "$(dirname "$run_file")"/.seed_spread_$$_*.yaml' EXIT
values=()
for seed in $(seq 1 "$seeds"); do
  # (A copy beside the run file, so that its relative design path still resolves.)
  copy="$(dirname "$run_file")/.seed_spread_$$_$seed.yaml"
  sed -E "s/^(  seed:) *[0-9]+/\1 $seed/" "$run_file" > "$copy"
  grep -qE "^  seed: $seed\b" "$copy" || { echo "seed_spread: $run_file: no 'seed:' line under optimizer" >&2; exit 2; }
  if ! build/flapir optimize "$copy" -o "$work/seed$seed" > "$work/seed$seed.log" 2>&1; then
    tail -5 "$work/seed$seed.log" >&2
    exit 1
  fi
  rm -f "$copy"
  # status.yaml's best (after the refinement): the line after "objectives:".
  best=$(awk '/^  objectives:/ {getline; print $2; exit}' "$work/seed$seed/status.yaml")
  printf 'seed %d: %s\n' "$seed" "$best"
  values+=("$best")
done
/usr/bin/python3 -c "import statistics,sys; v=[float(x) for x in sys.argv[1:]]; m=statistics.median(v); print('spread %.3f %% (median %.6g)' % (100*(max(v)-min(v))/abs(m), m))" "${values[@]}"
