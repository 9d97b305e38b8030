#!/usr/bin/env bash
# FlapIR's optimisers against pagmo2's DE family (sade, de1220, de) on the twelve analytic
# problems, 10 and 30 variables, at 1,000 and 10,000 evaluations per variable, 11 seeds
# (README "Optimiser comparison"). Installs libpagmo-dev and python3-scipy (for the rank test)
# when missing, builds tests/benchmarks/de_comparison, runs it (about 90 minutes on one core,
# most of it the 30-variable, 300,000-evaluation set) and writes
# results/de_comparison/d<D>_b<budget>.csv and table.md.
# Usage: scripts/compare_de.sh [seeds]   (default 11)
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/deps.sh python3-scipy libpagmo-dev
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DFLAPIR_WERROR=ON > /dev/null
cmake --build build --parallel 2 --target de_comparison
seeds=${1:-11}
out=results/de_comparison
mkdir -p "$out"
files=()
for case in "10 10000" "10 100000" "30 30000" "30 300000"; do
  set -- $case
  file="$out/d$1_b$2.csv"
  build/tests/benchmarks/de_comparison "$1" "$2" "$seeds" > "$file.tmp"
  mv "$file.tmp" "$file"
  files+=("$file")
done
/usr/bin/python3 scripts/compare_de.py "${files[@]}" > "$out/table.md.tmp"
mv "$out/table.md.tmp" "$out/table.md"
cat "$out/table.md"
