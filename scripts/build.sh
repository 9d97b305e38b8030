#!/usr/bin/env bash
# Configures and builds FlapIR in Release into build/ (warnings are errors).
# Usage: scripts/build.sh [TARGET...]
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DFLAPIR_WERROR=ON > /dev/null
if [ $# -gt 0 ]; then
  for t in "$@"; do cmake --build build --parallel 2 --target "$t"; done
else
  cmake --build build --parallel 2
fi
