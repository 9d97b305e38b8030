#!/usr/bin/env bash
# FlapIR's optimisers against pagmo2's DE family (sade, de1220, de) and SciPy's
# differential_evolution on the twelve analytic problems, 10 and 30 variables, at 1,000 and
# 10,000 evaluations per variable, 11 seeds (README "The optimiser against pagmo2"). Installs
# libpagmo-dev and python3-scipy when missing, builds tests/benchmarks/de_comparison and the
# Python module, runs them and writes results/de_comparison/d<D>_b<budget>.csv (FlapIR and
# pagmo: about 15 minutes on one core, 10 of them the 30-variable, 300,000-evaluation set),
# d<D>_b<budget>_scipy.csv (tests/benchmarks/scipy_comparison.py, vectorized: 10-30 us per
# evaluation, about 35 minutes on one core, 33 of them the two long sets) and table.md.
# Usage: scripts/compare_de.sh [seeds] [all|scipy|table]   (default 11 all; scipy: only SciPy's
#        runs, table: only the table from the CSV files there)
set -euo pipefail
cd "$(dirname "$0")/.."
seeds=${1:-11}
part=${2:-all}
out=results/de_comparison
mkdir -p "$out"
cases=("10 10000" "10 100000" "30 30000" "30 300000")
if [ "$part" != table ]; then
  scripts/deps.sh python3-scipy libpagmo-dev
  cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DFLAPIR_WERROR=ON > /dev/null
  cmake --build build --parallel 2 --target de_comparison flapir_python_core
fi
files=()
for case in "${cases[@]}"; do
  set -- $case
  file="$out/d$1_b$2.csv"
  if [ "$part" = all ]; then
    build/tests/benchmarks/de_comparison "$1" "$2" "$seeds" > "$file.tmp"
    mv "$file.tmp" "$file"
  fi
  if [ "$part" = all ] || [ "$part" = scipy ]; then
    PYTHONPATH=build/python /usr/bin/python3 tests/benchmarks/scipy_comparison.py "$1" "$2" "$seeds" \
      > "$out/d$1_b$2_scipy.csv.tmp"
    mv "$out/d$1_b$2_scipy.csv.tmp" "$out/d$1_b$2_scipy.csv"
  fi
  files+=("$file")
done
/usr/bin/python3 scripts/compare_de.py "${files[@]}" > "$out/table.md.tmp"
mv "$out/table.md.tmp" "$out/table.md"
cat "$out/table.md"
