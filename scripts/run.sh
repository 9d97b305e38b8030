#!/usr/bin/env bash
# The main job: installs what is missing, builds, and runs the shipped default optimisation
# (configs/default.yaml, about a minute on 2 cores) into results/default/, replacing an earlier
# run there; then writes its report (results/default/report/report.html) and simulates its
# best design into results/default/best/.
# Extra arguments go to flapir optimize (e.g. --threads 1).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh flapir
build/flapir optimize configs/default.yaml -o results/default --overwrite "$@"
build/flapir report results/default
exec build/flapir simulate results/default/best.yaml -o results/default/best
