#!/usr/bin/env bash
# Regenerates the golden files of tests/golden/ from the current build. Run it only when a
# change of numbers is intended, and commit the new files on their own, saying why they
# changed. BUILD_DIR (default build) selects the build.
set -euo pipefail
cd "$(dirname "$0")/.."
uavnav="${BUILD_DIR:-build}/uavnav"
golden=tests/golden
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$uavnav" train --algo dqn-replay --points 6 --episodes 20 --seed 1001 --quiet --out "$work/model"
while IFS='|' read -r name args; do
  case "$name" in ''|'#'*) continue ;; esac
  args=${args//MODEL/$work/model}
  # shellcheck disable=SC2086  # the arguments are words
  "$uavnav" $args > "$golden/$name"
  echo "wrote $golden/$name"
done < "$golden/cases.txt"
# A small reproduction: its CSVs and report.
"$uavnav" sweep --no-plot --jobs 1 --config tests/data/tiny_sweep.toml --out "$work/sweep" 2>/dev/null
mkdir -p "$golden/tiny_sweep"
for f in csv/tiny_reward.csv csv/tiny_aoi.csv report.md; do
  cp "$work/sweep/$f" "$golden/tiny_sweep/$(basename "$f")"
  echo "wrote $golden/tiny_sweep/$(basename "$f")"
done
