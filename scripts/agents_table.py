#!/usr/bin/env python3
"""The learning agents against the baselines, per training seed (README, docs/agents.md).

For each seed S: `uavnav train --algo dqn-replay|dqn --points P --seed S`, then
`uavnav evaluate --model DIR --episodes N --seed S` and
`uavnav simulate --policy greedy|random --points P --episodes N --seed S` (the same test
episodes on the same graph). Prints a Markdown table of mean +- 95% CI over the N test
episodes, and the training wall times; writes everything to OUT/agents.json.
Extra `--set key=value` arguments go to every command.
"""
import argparse
import json
import pathlib
import subprocess
import sys

METRICS = [("cumulative_reward", "cumulative reward", 2), ("mean_aoi", "mean AoI", 3),
           ("mean_ee_normalised", "mean EE (norm.)", 3)]


def run_json(cmd):
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    return json.loads(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--uavnav", default="build/uavnav")
    ap.add_argument("--points", type=int, default=14)
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
    ap.add_argument("--episodes", type=int, default=100, help="test episodes")
    ap.add_argument("--out", default="results/agents")
    ap.add_argument("--set", action="append", default=[], dest="sets")
    args = ap.parse_args()
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    sets = [x for s in args.sets for x in ("--set", s)]
    common = ["--points", str(args.points)] + sets
    rows, timing = [], {}
    for seed in args.seeds:
        for algo in ("dqn-replay", "dqn"):
            model = out / f"{algo}-{seed}"
            subprocess.run([args.uavnav, "train", "--algo", algo, "--seed", str(seed), "--out",
                            str(model), "--quiet"] + common, check=True,
                           stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            timing[f"{algo}-{seed}"] = json.loads((model / "timing.json").read_text())["wall_s"]
            r = run_json([args.uavnav, "evaluate", "--model", str(model), "--episodes",
                          str(args.episodes), "--seed", str(seed), "--json"])
            rows.append((seed, algo, r["metrics"]))
        for policy in ("greedy", "random"):
            r = run_json([args.uavnav, "simulate", "--policy", policy, "--episodes",
                          str(args.episodes), "--seed", str(seed), "--json"] + common)
            rows.append((seed, policy, r["metrics"]))
    (out / "agents.json").write_text(json.dumps(
        {"points": args.points, "episodes": args.episodes, "sets": args.sets,
         "training_wall_s": timing,
         "rows": [{"seed": s, "policy": p, "metrics": m} for s, p, m in rows]}, indent=1))
    print("| seed | policy | " + " | ".join(label for _, label, _ in METRICS) + " |")
    print("|---|---|" + "---|" * len(METRICS))
    for seed, policy, m in rows:
        cells = [f"{m[k]['mean']:.{d}f} ± {m[k]['ci95']:.{d}f}" for k, _, d in METRICS]
        print(f"| {seed} | {policy} | " + " | ".join(cells) + " |")
    walls = [v for k, v in timing.items() if k.startswith("dqn-replay")]
    print(f"\ndqn-replay training wall time: {', '.join(f'{w:.1f}' for w in walls)} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
