#!/usr/bin/env bash
# Measures the hot paths (Google Benchmark, one core) and, in the same run, the optional PyTorch
# DQN anchor ../shared/anchors/dqn_torch.py (outside this repository; skipped when it or
# python3-torch is missing), so speeds can be quoted as ratios.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/bootstrap.sh
scripts/build.sh
"${BUILD_DIR:-build}"/bench/uavnav_bench --benchmark_min_time=1 --benchmark_repetitions=3 \
  --benchmark_report_aggregates_only=true "$@"
anchor=../shared/anchors/dqn_torch.py
if [ -f "$anchor" ] && /usr/bin/python3 -c 'import torch' 2>/dev/null; then
  LD_LIBRARY_PATH=/usr/lib/x86_64-linux-gnu/openblas-pthread OPENBLAS_NUM_THREADS=1 \
    /usr/bin/python3 "$anchor" 1
else
  echo "PyTorch anchor skipped (needs python3-torch python3-numpy libopenblas0-pthread and $anchor)"
fi
