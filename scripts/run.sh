#!/usr/bin/env bash
# The main job: installs what is missing, builds, and runs the shipped default design.
# Output: results/default_design/{history.csv, summary.yaml, design.yaml}.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh flapir
exec build/flapir simulate configs/default_design.yaml -o results/default_design "$@"
