#!/usr/bin/env bash
# Installs FlapIR's build and run dependencies from Debian's packages when any is missing.
# This list is the one place the dependencies are named (python3-matplotlib draws the
# pictures of flapir report; python3-dev, pybind11-dev and python3-numpy build the Python module,
# python3-pytest runs its tests; libopenmpi-dev and openmpi-bin build and run cluster runs).
set -euo pipefail
packages=(build-essential cmake libeigen3-dev libnlopt-cxx-dev libyaml-cpp-dev libgtest-dev
          libbenchmark-dev libcli11-dev python3-matplotlib python3-dev pybind11-dev python3-numpy
          python3-pytest libopenmpi-dev openmpi-bin)
missing=()
for p in "${packages[@]}" "$@"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}" >&2
  if [ "$(id -u)" -ne 0 ]; then sudo=sudo; else sudo=; fi
  $sudo apt-get update -q
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
fi
