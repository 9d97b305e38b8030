#!/usr/bin/env bash
# FlapIR's DE against SciPy's differential_evolution and pagmo2's de on the analytic problems
# (README "Speed": DE comparison). Installs python3-scipy and libpagmo-dev when missing, builds
# tests/benchmarks/de_comparison, runs all three (about 20 minutes, SciPy being the slow one)
# and writes results/de_comparison/{flapir_pagmo.csv, scipy.csv, table.md}.
# Usage: scripts/compare_de.sh [budget [seeds]]   (defaults 50000 evaluations, 101 seeds)
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/deps.sh python3-scipy libpagmo-dev
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DFLAPIR_WERROR=ON > /dev/null
cmake --build build --parallel 2 --target de_comparison
out=results/de_comparison
mkdir -p "$out"
build/tests/benchmarks/de_comparison "$@" > "$out/flapir_pagmo.csv.tmp"
mv "$out/flapir_pagmo.csv.tmp" "$out/flapir_pagmo.csv"
/usr/bin/python3 scripts/compare_de.py "$@" > "$out/scipy.csv.tmp"
mv "$out/scipy.csv.tmp" "$out/scipy.csv"
/usr/bin/python3 scripts/compare_de.py --table "$out/flapir_pagmo.csv" "$out/scipy.csv" > "$out/table.md"
cat "$out/table.md"
