#!/usr/bin/env bash
# Configures and builds uavnav. BUILD_DIR (default build), UAVNAV_SANITIZE=1 and
# UAVNAV_WERROR=1 (warnings are errors; CI) are honoured. The sanitizer build leaves out the
# benchmarks and the Python module (it would need the ASan runtime preloaded into Python).
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${BUILD_DIR:-build}
sanitize=OFF
benchmarks=ON
werror=OFF
python=ON
if [ "${UAVNAV_SANITIZE:-0}" = 1 ]; then sanitize=ON; benchmarks=OFF; python=OFF; fi
if [ "${UAVNAV_WERROR:-0}" = 1 ]; then werror=ON; fi
cmake -S . -B "$build_dir" -G Ninja -DUAVNAV_SANITIZE="$sanitize" \
  -DUAVNAV_BUILD_BENCHMARKS="$benchmarks" -DUAVNAV_WERROR="$werror" \
  -DUAVNAV_BUILD_PYTHON="$python" >/dev/null
cmake --build "$build_dir" -j "$(nproc)"
