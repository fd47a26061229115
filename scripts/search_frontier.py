#!/usr/bin/env python3
"""Reward against test time for the planner's search and the agent's (docs/planner.md, "The
agent as the rollout policy"): one curve per searcher over its candidates K, from the
agents.json files of `scripts/agents_table.py --search K ...`.

Each point is the mean over the seeds of a policy's mean cumulative reward (eq. 19), with the
95% t-interval over the seeds, at the mean test wall time per seed that agents_table.py
recorded for that row (so only points of one run compare). The agent alone is its curve's
K = 1 point; the planner row (its default 16 candidates) counts as planner-c16; the strongest
baselines present (greedy-shaped, greedy) are drawn as horizontal lines.
"""
import argparse
import json
import math
import pathlib
import re
import sys

T95 = [12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179,
       2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064,
       2.060, 2.056, 2.052, 2.048, 2.045, 2.042]


def fail(message):
    print(f"search_frontier: {message}", file=sys.stderr)
    sys.exit(2)


def mean_ci(values):
    n = len(values)
    mean = sum(values) / n
    if n < 2:
        return mean, 0.0
    sd = math.sqrt(sum((v - mean) ** 2 for v in values) / (n - 1))
    return mean, T95[min(n - 1, 30) - 1] * sd / math.sqrt(n)


def curves(rows, agent):
    """{label: [(K, wall mean, reward mean, reward ci)]} for the agent and the planner."""
    by_policy = {}
    for r in rows:
        by_policy.setdefault(r["policy"], []).append(r)
    out = {agent: [], "planner": []}
    for policy, rs in by_policy.items():
        if policy == agent:
            label, k = agent, 1
        elif policy == "planner":
            label, k = "planner", 16
        else:
            m = re.fullmatch(re.escape(agent) + r"\+search(\d+)", policy) or \
                re.fullmatch(r"planner-c(\d+)", policy)
            if not m:
                continue
            label, k = (agent if policy.startswith(agent) else "planner"), int(m.group(1))
        if any(p[0] == k for p in out[label]):
            continue  # planner and planner-c16 are the same policy
        if any("wall_s" not in r for r in rs):
            fail(f"rows of {policy} have no wall_s (agents_table.py --search writes it)")
        reward, ci = mean_ci([r["metrics"]["cumulative_reward"]["mean"] for r in rs])
        wall = sum(r["wall_s"] for r in rs) / len(rs)
        out[label].append((k, wall, reward, ci))
    return {label: sorted(points) for label, points in out.items() if points}, by_policy


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("files", nargs="+", help="agents.json files of agents_table.py --search")
    ap.add_argument("--agent", default="uavnav")
    ap.add_argument("--out", required=True, help="output image (.png or .pdf)")
    ap.add_argument("--title", default="")
    args = ap.parse_args()
    rows, points = [], set()
    for f in args.files:
        data = json.loads(pathlib.Path(f).read_text())
        rows += data["rows"]
        points.add(data["points"])
    if len(points) != 1:
        fail(f"the files are of several |P| ({sorted(points)}); give one")
    lines, by_policy = curves(rows, args.agent)
    if len(lines) < 2 or any(len(v) < 2 for v in lines.values()):
        fail("need at least two K for both the agent and the planner (agents_table.py --search "
             "K ...)")
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    styles = {args.agent: ("tab:red", "o"), "planner": ("black", "s")}
    for label, pts in lines.items():
        color, marker = styles[label]
        name = f"{args.agent}, searching (K = 1: alone)" if label == args.agent else \
            "planner (greedy-shaped rollouts)"
        ax.errorbar([p[1] for p in pts], [p[2] for p in pts], yerr=[p[3] for p in pts],
                    color=color, marker=marker, capsize=3, label=name)
        for k, wall, reward, _ in pts:
            ax.annotate(f"K={k}", (wall, reward), textcoords="offset points", xytext=(5, -12),
                        fontsize=8, color=color)
    for baseline, color in (("greedy-shaped", "tab:blue"), ("greedy", "tab:green")):
        if baseline in by_policy:
            mean, _ = mean_ci([r["metrics"]["cumulative_reward"]["mean"]
                               for r in by_policy[baseline]])
            ax.axhline(mean, color=color, linestyle=":", label=f"{baseline} (no search)")
    ax.set_xscale("log")
    ax.set_xlabel("test wall time per seed (s, this run)")
    ax.set_ylabel("cumulative reward (eq. 19), mean over seeds")
    seeds = sorted({r["seed"] for r in rows})
    ax.set_title(args.title or f"|P| = {points.pop()}, {len(seeds)} seeds "
                 f"({seeds[0]}-{seeds[-1]}), 95% CI over seeds")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8, loc="lower right")
    fig.tight_layout()
    out = pathlib.Path(args.out)
    tmp = out.with_name(out.name + ".tmp" + out.suffix)
    fig.savefig(tmp, dpi=120)
    tmp.replace(out)
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
