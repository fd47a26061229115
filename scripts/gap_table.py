#!/usr/bin/env python3
"""Each policy's gap to the references (README, docs/planner.md), from `--gap` itself.

1. At the paper's size (|P| = 14, 3 UAVs, T = 60): `uavnav simulate --policy B --gap planner`
   for every baseline B and for the planner with mcts, and `uavnav evaluate --gap planner` of a
   dqn-replay model trained with `uavnav train --seed S`; every run on the same graph and the
   same N test episodes, so the gaps are paired over episodes.
2. On small instances (|P| = 6; |U| = 1, T = 10 and |U| = 2, T = 6): the same with
   `--gap planner,oracle`.
Prints Markdown tables (mean +- 95% CI over the episodes) and writes OUT/gaps.json. The
default seed 1001 belongs to the validation set 1001-1010 (docs/protocol.md): no default of
the planner or of a baseline was changed after a look at it, but it is no test seed.
"""
import argparse
import json
import pathlib
import subprocess

POLICIES = ("greedy", "greedy-shaped", "patrol", "random-safe", "planner")


def run_json(cmd):
    return json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)


def pm(v, digits):
    return f"{v['mean']:.{digits}f} ± {v['ci95']:.{digits}f}"


def row(name, report, refs):
    m = report["metrics"]
    cells = [name, pm(m["cumulative_reward"], 2), pm(m["mean_ee_bit_per_j"], 0)]
    if "gaps" not in report:
        return "| " + " | ".join(cells + ["n/a"] * (2 * len(refs))) + " |"
    for ref in refs:
        g = report["gaps"][ref]
        ee = g.get("mean_ee_bit_per_j_gap_percent")
        cells += [pm(g["cumulative_reward_gap"], 2) + f" ({pm(g['cumulative_reward_gap_percent'], 1)} %)",
                  (pm(ee, 1) + " %") if ee else "n/a"]
    return "| " + " | ".join(cells) + " |"


def table(title, reports, refs):
    head = ["policy", "cumulative reward", "mean EE (bit/J)"]
    for ref in refs:
        head += [f"reward gap to {ref}", f"EE gap to {ref}"]
    lines = [f"**{title}**", "", "| " + " | ".join(head) + " |",
             "|" + "---|" * len(head)]
    lines += [row(name, r, refs) for name, r in reports]
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--uavnav", default="build/uavnav")
    ap.add_argument("--seed", type=int, default=1001)
    ap.add_argument("--episodes", type=int, default=100)
    ap.add_argument("--out", default="results/gaps")
    args = ap.parse_args()
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    u, s, n = args.uavnav, str(args.seed), str(args.episodes)
    result = {}
    # 1. The paper's size.
    reports = []
    for p in POLICIES:
        reports.append((p, run_json([u, "simulate", "--policy", p, "--points", "14", "--episodes", n,
                                     "--seed", s, "--json", "--gap", "planner"])))
    # No --gap here: the reference would be configured the same way (mcts too).
    reports.append(("planner, mcts 128 iterations", run_json(
        [u, "simulate", "--policy", "planner", "--points", "14", "--episodes", n, "--seed", s,
         "--json", "--set", "planner.method=mcts"])))
    model = out / "dqn-replay-p14"
    subprocess.run([u, "train", "--algo", "dqn-replay", "--points", "14", "--seed", s, "--quiet",
                    "--out", str(model)], check=True)
    reports.append(("dqn-replay (trained, 1000 episodes)", run_json(
        [u, "evaluate", "--model", str(model), "--episodes", n, "--seed", s, "--json", "--gap",
         "planner"])))
    result["p14"] = dict(reports)
    print(table(f"|P| = 14, |U| = 3, T = 60; seed {s}, {n} test episodes", reports, ["planner"]))
    print()
    # 2. Small instances, with the oracle.
    for uavs, horizon in ((1, 10), (2, 6)):
        small = ["--points", "6", "--set", f"scenario.num_uavs={uavs}", "--set",
                 f"scenario.horizon_slots={horizon}"]
        reports = []
        for p in POLICIES:
            reports.append((p, run_json([u, "simulate", "--policy", p, "--episodes", n, "--seed", s,
                                         "--json", "--gap", "planner,oracle"] + small)))
        key = f"p6_u{uavs}_t{horizon}"
        result[key] = dict(reports)
        print(table(f"|P| = 6, |U| = {uavs}, T = {horizon}; seed {s}, {n} test episodes", reports,
                    ["planner", "oracle"]))
        print()
    (out / "gaps.json").write_text(json.dumps(result, indent=2) + "\n")


if __name__ == "__main__":
    main()
