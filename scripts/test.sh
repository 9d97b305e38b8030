#!/usr/bin/env bash
# Installs what is missing, builds everything in Release and runs the test suite.
# Usage: scripts/test.sh [ctest arguments, e.g. -L unit]
set -euo pipefail
cd "$(dirname "$0")/.."
# Test dependencies, not the main job's: chromium (the report test opens report.html headless),
# python3-scipy and python3-pandas (the Python module's tests use them as its users do),
# slurm-wlm and munge (a one-node Slurm runs the batch-script example).
scripts/deps.sh chromium python3-scipy python3-pandas slurm-wlm munge
scripts/build.sh
cd build
exec ctest --output-on-failure --timeout 600 "$@"
