#!/usr/bin/env bash
# Configures and builds uavnav. BUILD_DIR (default build) and UAVNAV_SANITIZE=1 are honoured.
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${BUILD_DIR:-build}
sanitize=OFF
benchmarks=ON
if [ "${UAVNAV_SANITIZE:-0}" = 1 ]; then sanitize=ON; benchmarks=OFF; fi
cmake -S . -B "$build_dir" -G Ninja -DUAVNAV_SANITIZE="$sanitize" \
  -DUAVNAV_BUILD_BENCHMARKS="$benchmarks" >/dev/null
cmake --build "$build_dir" -j "$(nproc)"
