#!/usr/bin/env bash
# FlapIR's Pareto optimisers (DEMO, GDE3) against pagmo2's NSGA-II on ZDT1, 2, 3 (30 variables),
# ZDT4, ZDT6 (10) and DTLZ2 (three objectives, 12 variables), population 100, 25,100
# evaluations, 11 seeds (README "The optimiser against pagmo2"). Installs libpagmo-dev and
# python3-scipy (for the rank test) when missing, builds tests/benchmarks/pareto_comparison,
# runs it (about 10 minutes on one core) and writes results/de_comparison/pareto.csv and
# pareto.md.
# Usage: scripts/compare_pareto.sh [seeds]   (default 11)
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/deps.sh python3-scipy libpagmo-dev
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DFLAPIR_WERROR=ON > /dev/null
cmake --build build --parallel 2 --target pareto_comparison
out=results/de_comparison
mkdir -p "$out"
build/tests/benchmarks/pareto_comparison 100 25100 "${1:-11}" > "$out/pareto.csv.tmp"
mv "$out/pareto.csv.tmp" "$out/pareto.csv"
/usr/bin/python3 scripts/compare_pareto.py "$out/pareto.csv" > "$out/pareto.md.tmp"
mv "$out/pareto.md.tmp" "$out/pareto.md"
cat "$out/pareto.md"
