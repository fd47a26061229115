#!/usr/bin/env bash
# The package install of docs/python.md, offline: pip builds the module with the project's
# CMake and installs it into a target folder without touching any package index (--no-deps:
# Debian's numpy is used); the installed package then runs from another directory.
# Usage: install_test.sh PYTHON SOURCE_DIR WORK_DIR   (ctest label "slow")
set -euo pipefail
python=$1 source_dir=$2 work=$3
rm -rf "$work" && mkdir -p "$work/src" "$work/site" "$work/elsewhere"
# A copy of the source tree (what git would commit): pip's in-tree build must not leave its
# build folders in the checkout.
cd "$source_dir"
if git rev-parse --show-toplevel >/dev/null 2>&1; then
  git ls-files -z --cached --others --exclude-standard | tar --null -T - -cf - | tar -C "$work/src" -xf -
else
  tar --exclude='./build*' -cf - . | tar -C "$work/src" -xf -
fi
PIP_NO_INDEX=1 PIP_DISABLE_PIP_VERSION_CHECK=1 "$python" -m pip install --quiet \
  --no-build-isolation --no-deps --target "$work/site" "$work/src/python"
cd "$work/elsewhere"
PYTHONPATH="$work/site" "$python" - <<'PY'
import os, uavnav
assert os.path.dirname(uavnav.__file__).endswith("site/uavnav"), uavnav.__file__
r = uavnav.simulate("greedy", episodes=2, seed=1, config={"scenario.num_points": 6})
env = uavnav.UavRelayEnv(config={"scenario.num_points": 6})
env.reset(seed=1)
print("installed uavnav from", uavnav.__file__, "greedy",
      round(r["metrics"]["cumulative_reward"]["mean"], 3))
PY
