#!/usr/bin/env bash
# The validation gallery: runs the solver against Wagner, Theodorsen, Prandtl/Glauert and
# Garrick and on the thesis validation cases, and writes results/validation/ (one picture per
# comparison and README.md, the table of errors). Installs what is missing; about a minute.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh validation_gallery
data=$(mktemp -d)
trap 'rm -rf "$data"' EXIT
build/validation_gallery "$data"
rm -rf results/validation.tmp
/usr/bin/python3 scripts/plot_validation.py "$data" results/validation.tmp
rm -rf results/validation
mv results/validation.tmp results/validation
echo "wrote results/validation/ ($(ls results/validation | wc -l) files)"
