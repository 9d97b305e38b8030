#!/usr/bin/env bash
# Builds FlapIR and installs it into PREFIX (default /usr/local): bin/flapir, the static
# libraries, headers and CMake package (find_package(flapir)), share/flapir/scripts (the
# report's plotting scripts) and the Python package flapir in lib/python3.X/dist-packages
# (on Debian's python3 path for /usr/local). Usage: scripts/install.sh [PREFIX]
set -euo pipefail
cd "$(dirname "$0")/.."
prefix="${1:-/usr/local}"
scripts/build.sh
mkdir -p "$prefix" 2>/dev/null || true
if [ -w "$prefix" ]; then sudo=; else sudo=sudo; fi
$sudo cmake --install build --prefix "$prefix"
