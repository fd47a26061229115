#!/usr/bin/env bash
# Sets up, builds and runs the whole default test suite (long reproductions excluded).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/bootstrap.sh
scripts/build.sh
ctest --test-dir "${BUILD_DIR:-build}" -LE long --output-on-failure -j "$(nproc)"
