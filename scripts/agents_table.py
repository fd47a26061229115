#!/usr/bin/env python3
"""The learning agents against the whole ladder of baselines, per seed (README, docs/agents.md).

For each seed S: `uavnav train --algo A --points P --seed S` for every agent A (`--agents`;
dqn-replay and dqn by default, uavnav too), then
`uavnav evaluate --model DIR --episodes N --seed S` and
`uavnav simulate --policy B --points P --episodes N --seed S` for every baseline B (the same
test episodes on the same graph). Prints a Markdown table of mean +- 95% CI over the N test
episodes, then the paired gap over seeds (mean and 95% t-interval of the per-seed
differences) of each agent against each baseline, and the training wall times; writes
everything to OUT/agents.json. Extra `--set key=value` arguments go to every command.
The default seeds 1001-1010 are a validation set (docs/protocol.md): they judged three
successive uavnav defaults, so a uavnav result on them is a validation result.
`--search K ...` adds test-time search (docs/planner.md, "The agent as the rollout policy"): for
each agent, `uavnav evaluate --search-candidates K` as the row AGENT+searchK, and for each K the
planner with K candidates (`--set planner.candidates=K`) as the baseline row planner-cK, so
every search is paired with the planner of the same budget; each row's evaluation wall time is
kept too. `--from-json` prints the tables of earlier runs; `--from-runs RUNS.json --points P`
those of a reproduction's jobs at one |P| (`uavnav reproduce` writes runs.json; nothing is
run).
"""
import argparse
import json
import math
import pathlib
import subprocess
import sys
import time

METRICS = [("cumulative_reward", "cumulative reward", 2), ("mean_aoi", "mean AoI", 3),
           ("mean_ee_normalised", "mean EE (norm.)", 3)]
AGENTS = ("dqn-replay", "dqn")
BASELINES = ("greedy", "greedy-shaped", "patrol", "random-safe", "random")
# Two-sided 95% Student t quantiles, dof 1..30.
T95 = [12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179,
       2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064,
       2.060, 2.056, 2.052, 2.048, 2.045, 2.042]


def paired(diffs):
    n = len(diffs)
    mean = sum(diffs) / n
    if n < 2:
        return mean, float("nan")
    sd = math.sqrt(sum((d - mean) ** 2 for d in diffs) / (n - 1))
    return mean, T95[min(n - 1, 30) - 1] * sd / math.sqrt(n)


def search_rows(agents, baselines, search):
    """The agent and baseline rows, with those of --search K added."""
    return (agents + [f"{a}+search{k}" for a in agents for k in search],
            baselines + [f"planner-c{k}" for k in search])


def run_json(cmd):
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    return json.loads(out)


def print_tables(rows, seeds, agents, baselines, timing, eval_wall=None):
    print("| seed | policy | " + " | ".join(label for _, label, _ in METRICS) + " |")
    print("|---|---|" + "---|" * len(METRICS))
    for seed, policy, m in rows:
        cells = [f"{m[k]['mean']:.{d}f}" + (f" ± {m[k]['ci95']:.{d}f}" if "ci95" in m[k] else "")
                 for k, _, d in METRICS]
        print(f"| {seed} | {policy} | " + " | ".join(cells) + " |")
    by = {(seed, policy): m for seed, policy, m in rows}
    print("\nPaired over the seeds: agent minus baseline (for AoI: baseline minus agent), "
          "mean ± 95% CI; positive = the agent is better.\n")
    print("| agent | baseline | " + " | ".join(label for _, label, _ in METRICS) +
          " | reward (% of baseline) | EE (% of baseline) |")
    print("|---|---|" + "---|" * (len(METRICS) + 2))
    for agent in agents:
        for base in baselines:
            missing = [s for s in seeds if (s, agent) not in by or (s, base) not in by]
            if missing:
                print(f"agents_table: no paired rows of {agent} and {base} for seeds "
                      f"{missing}; add the files that hold them to --from-json", file=sys.stderr)
                sys.exit(2)
            cells = []
            for k, _, d in METRICS:
                sign = -1.0 if k == "mean_aoi" else 1.0
                diffs = [sign * (by[(s, agent)][k]["mean"] - by[(s, base)][k]["mean"])
                         for s in seeds]
                mean, ci = paired(diffs)
                cells.append(f"{mean:+.{d}f} ± {ci:.{d}f}")
            # The same gaps in percent of the baseline's mean over the seeds.
            for k, _, d in METRICS:
                if k == "mean_aoi":
                    continue
                ref = sum(by[(s, base)][k]["mean"] for s in seeds) / len(seeds)
                diffs = [(by[(s, agent)][k]["mean"] - by[(s, base)][k]["mean"]) / abs(ref) * 100
                         for s in seeds]
                mean, ci = paired(diffs)
                cells.append(f"{mean:+.1f} % ± {ci:.1f} %")
            print(f"| {agent} | {base} | " + " | ".join(cells) + " |")
    for agent in agents:
        walls = [v for k, v in timing.items() if k.startswith(agent + "-")]
        if not walls:
            continue
        print(f"\n{agent} training wall time: {', '.join(f'{w:.1f}' for w in walls)} s")
    if eval_wall:
        print("\nTest wall time per seed (s, mean over the seeds):")
        for policy in sorted({p for _, p in eval_wall}):
            walls = [w for (_, p), w in eval_wall.items() if p == policy]
            print(f"- {policy}: {sum(walls) / len(walls):.1f}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--uavnav", default="build/uavnav")
    ap.add_argument("--points", type=int, default=14)
    ap.add_argument("--seeds", type=int, nargs="+", default=list(range(1001, 1011)))
    ap.add_argument("--episodes", type=int, default=100, help="test episodes")
    ap.add_argument("--out", default="results/agents")
    ap.add_argument("--set", action="append", default=[], dest="sets")
    ap.add_argument("--agents", nargs="+", default=list(AGENTS))
    ap.add_argument("--search", type=int, nargs="+", default=[], metavar="K",
                    help="also evaluate each agent searching with K candidates per decision "
                         "(AGENT+searchK) and the planner with K candidates (planner-cK)")
    ap.add_argument("--baselines", nargs="+", default=list(BASELINES),
                    help="policies of `uavnav simulate`; planner gives the gap to the planner")
    ap.add_argument("--reuse-models", action="store_true",
                    help="evaluate OUT/ALGO-SEED when it already holds a finished run instead of "
                         "training it again: `uavnav train --resume` checks that its seed and "
                         "config are these (exit 2 otherwise) and has nothing left to train")
    ap.add_argument("--from-json", nargs="+", default=[], metavar="FILE",
                    help="print the tables of earlier runs (agents.json files, e.g. of seed "
                         "ranges run in parallel) instead of running anything")
    ap.add_argument("--from-runs", metavar="FILE",
                    help="print the tables of a reproduction instead (its runs.json, e.g. "
                         "docs/results/runs.json): the jobs of --experiment at --points, one "
                         "row per seed and algorithm (job means, so no per-row CI)")
    ap.add_argument("--experiment", default="fig3-7",
                    help="with --from-runs: the experiment whose points are scenario.num_points")
    args = ap.parse_args()
    if args.from_runs:
        point = f"{args.experiment} scenario.num_points={args.points} "
        rows = [(j["seed"], j["algorithm"], {k: {"mean": v} for k, v in j["metrics"].items()})
                for j in json.loads(pathlib.Path(args.from_runs).read_text())
                if j["description"].startswith(point)]
        if not rows:
            print(f"agents_table: {args.from_runs} has no job of '{point.strip()}'",
                  file=sys.stderr)
            sys.exit(2)
        rows.sort(key=lambda r: r[0])
        seeds = sorted({s for s, _, _ in rows})
        agents = [a for a in args.agents if any(p == a for _, p, _ in rows)]
        baselines = [b for b in args.baselines if any(p == b for _, p, _ in rows)]
        print_tables(rows, seeds, agents, baselines, {})
        return 0
    if args.from_json:
        rows, timing, eval_wall = [], {}, {}
        for f in args.from_json:
            data = json.loads(pathlib.Path(f).read_text())
            rows += [(r["seed"], r["policy"], r["metrics"]) for r in data["rows"]]
            timing.update(data["training_wall_s"])
            eval_wall.update({(r["seed"], r["policy"]): r["wall_s"] for r in data["rows"]
                              if "wall_s" in r})
        rows.sort(key=lambda r: r[0])  # by seed, each seed in its file's order
        seeds = sorted({s for s, _, _ in rows})
        agents, baselines = search_rows(args.agents, args.baselines, args.search)
        agents = [a for a in agents if any(p == a for _, p, _ in rows)]
        baselines = [b for b in baselines if any(p == b for _, p, _ in rows)]
        print_tables(rows, seeds, agents, baselines, timing, eval_wall)
        return 0
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    sets = [x for s in args.sets for x in ("--set", s)]
    common = ["--points", str(args.points)] + sets
    rows, timing, eval_wall = [], {}, {}

    def timed_row(seed, policy, cmd):
        start = time.monotonic()
        r = run_json(cmd)
        eval_wall[(seed, policy)] = time.monotonic() - start
        rows.append((seed, policy, r["metrics"]))

    for seed in args.seeds:
        for algo in args.agents:
            model = out / f"{algo}-{seed}"
            train = [args.uavnav, "train", "--algo", algo, "--seed", str(seed), "--out",
                     str(model), "--quiet"] + common
            reuse = args.reuse_models and (model / "model.uavnav").is_file()
            if reuse:
                # The training run's own time, not the check's (--resume rewrites timing.json).
                trained = (model / "timing.json").read_text()
                done = subprocess.run(train + ["--resume"], stdout=subprocess.DEVNULL,
                                      stderr=subprocess.PIPE, text=True)
                if done.returncode != 0:
                    print(f"agents_table: --reuse-models: {model}: {done.stderr.strip()}",
                          file=sys.stderr)
                    sys.exit(2)
                (model / "timing.json").write_text(trained)
            else:
                subprocess.run(train, check=True, stdout=subprocess.DEVNULL,
                               stderr=subprocess.DEVNULL)
            timing[f"{algo}-{seed}"] = json.loads((model / "timing.json").read_text())["wall_s"]
            evaluate = [args.uavnav, "evaluate", "--model", str(model), "--episodes",
                        str(args.episodes), "--seed", str(seed), "--json"]
            timed_row(seed, algo, evaluate)
            for k in args.search:
                timed_row(seed, f"{algo}+search{k}", evaluate + ["--search-candidates", str(k)])
        simulate = [args.uavnav, "simulate", "--episodes", str(args.episodes), "--seed",
                    str(seed), "--json"] + common
        for policy in args.baselines:
            timed_row(seed, policy, simulate + ["--policy", policy])
        for k in args.search:
            timed_row(seed, f"planner-c{k}",
                      simulate + ["--policy", "planner", "--set", f"planner.candidates={k}"])
    (out / "agents.json").write_text(json.dumps(
        {"points": args.points, "episodes": args.episodes, "sets": args.sets,
         "training_wall_s": timing,
         "rows": [{"seed": s, "policy": p, "metrics": m, "wall_s": eval_wall[(s, p)]}
                  for s, p, m in rows]}, indent=1))
    agents, baselines = search_rows(args.agents, args.baselines, args.search)
    print_tables(rows, args.seeds, agents, baselines, timing, eval_wall)
    return 0


if __name__ == "__main__":
    sys.exit(main())
