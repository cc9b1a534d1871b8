#!/usr/bin/env bash
# setup.sh -- install the Debian packages autobal needs (if missing) and
# build it into build/ (Release) and, with --sanitize, build-asan/.
set -euo pipefail
cd "$(dirname "$0")/.."
PACKAGES="build-essential cmake pkg-config libsundials-dev libnlopt-dev libceres-dev libyaml-dev
libcmocka-dev libgsl-dev libcsv-dev libopenmpi-dev openmpi-bin chromium python3-scipy python3-numpy
libavformat-dev libavcodec-dev libswscale-dev libavutil-dev libcairo2-dev libfontconfig-dev"
PACKAGES="$PACKAGES clang libomp-dev" # tests/fuzz: libFuzzer (scripts/fuzz.sh, AUTOBAL_FUZZ=ON)
missing=()
for p in $PACKAGES; do dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p"); done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}" >&2
  SUDO=""; [[ $(id -u) -ne 0 ]] && SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${missing[@]}" >/dev/null
fi
jobs=$(nproc)
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DAUTOBAL_MPI=ON >/dev/null
cmake --build build -j"$jobs"
if [[ ${1:-} == --sanitize ]]; then
  cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Debug -DAUTOBAL_SANITIZE=ON -DAUTOBAL_MPI=ON >/dev/null
  cmake --build build-asan -j"$jobs"
fi
