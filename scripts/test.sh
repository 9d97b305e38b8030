#!/usr/bin/env bash
# Installs what is missing, builds everything in Release and runs the test suite.
# Usage: scripts/test.sh [ctest arguments, e.g. -L unit]
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh
cd build
exec ctest --output-on-failure --timeout 600 "$@"
