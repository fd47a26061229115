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
log=$(mktemp)
if ! cmake -S . -B "$build_dir" -G Ninja -DUAVNAV_SANITIZE="$sanitize" \
  -DUAVNAV_BUILD_BENCHMARKS="$benchmarks" -DUAVNAV_WERROR="$werror" \
  -DUAVNAV_BUILD_PYTHON="$python" >"$log" 2>&1; then
  cat "$log"; rm -f "$log"; exit 1
fi
# Say which Python the bindings are built for (or why they are not).
grep -E 'uavnav: ' "$log" | sed 's/^-- //' || true
rm -f "$log"
cmake --build "$build_dir" -j "$(nproc)"
