#!/usr/bin/env bash
# Sets up, builds and runs the main job on the built-in paper scenario: the quick
# reproduction of the paper's tables and figures. Extra arguments go to `uavnav reproduce`.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/bootstrap.sh
scripts/build.sh
out=${OUT_DIR:-results/quick}
"${BUILD_DIR:-build}"/uavnav reproduce --quick --out "$out" "$@"
echo "Report: $out/report.md  Figures: $out/figures/"
