#!/usr/bin/env bash
# Installs what is missing, builds everything in Release and runs the test suite.
# Usage: scripts/test.sh [ctest arguments, e.g. -L unit]
set -euo pipefail
cd "$(dirname "$0")/.."
# chromium: the report test opens report.html headless (a test dependency, not the main job's).
scripts/deps.sh chromium
scripts/build.sh
cd build
exec ctest --output-on-failure --timeout 600 "$@"
