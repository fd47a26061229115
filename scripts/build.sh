#!/usr/bin/env bash
# Configures and builds uavnav. BUILD_DIR (default build), UAVNAV_SANITIZE=1 and
# UAVNAV_WERROR=1 (warnings are errors; CI) are honoured.
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${BUILD_DIR:-build}
sanitize=OFF
benchmarks=ON
werror=OFF
if [ "${UAVNAV_SANITIZE:-0}" = 1 ]; then sanitize=ON; benchmarks=OFF; fi
if [ "${UAVNAV_WERROR:-0}" = 1 ]; then werror=ON; fi
cmake -S . -B "$build_dir" -G Ninja -DUAVNAV_SANITIZE="$sanitize" \
  -DUAVNAV_BUILD_BENCHMARKS="$benchmarks" -DUAVNAV_WERROR="$werror" >/dev/null
cmake --build "$build_dir" -j "$(nproc)"
