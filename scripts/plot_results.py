#!/usr/bin/env python3
"""Draws the figures of a `uavnav reproduce` output directory from its CSV/JSON files only.

    python3 scripts/plot_results.py OUT_DIR

Reads OUT_DIR/csv/figures.json (which figures, labels), OUT_DIR/csv/<fig>.csv
(axis_value,algorithm,metric,mean,ci95,n), OUT_DIR/training_curves.csv and
OUT_DIR/trajectories/<algorithm>.json; writes OUT_DIR/figures/<name>.png and .pdf.
Restyle freely: nothing here is computed, only drawn.
"""
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

STYLE = {
    "dqn-replay": dict(color="tab:blue", marker="o", label="DQN with replay (proposed)"),
    "dqn": dict(color="tab:orange", marker="s", label="Baseline DQN"),
    "uavnav": dict(color="tab:cyan", marker="D", label="uavnav agent (docs/agents.md)"),
    # Baselines dashed, so that the agents stand out.
    "greedy": dict(color="tab:green", marker="^", linestyle="--", label="Greedy (paper)"),
    "greedy-shaped": dict(color="tab:olive", marker="v", linestyle="--",
                          label="Greedy, coverage-shaped"),
    "patrol": dict(color="tab:red", marker="d", linestyle="--", label="Patrol"),
    "random-safe": dict(color="tab:brown", marker="x", linestyle=":", label="Random (safe)"),
    "random": dict(color="tab:gray", marker="x", linestyle=":", label="Random"),
    "stay": dict(color="tab:purple", marker="+", linestyle=":", label="Stay"),
    # References (docs/planner.md): what a search over the simulator reaches.
    "planner": dict(color="black", marker="*", linestyle="-.", label="Rollout planner (reference)"),
    "oracle": dict(color="0.3", marker="P", linestyle="-.", label="Hindsight oracle (bound)"),
}

# No creation dates or software versions in the files: identical runs give identical bytes.
METADATA = {"png": {"Software": None}, "pdf": {"CreationDate": None, "Producer": None,
                                               "Creator": None}}


def style(algorithm):
    return STYLE.get(algorithm, dict(label=algorithm))


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def save(fig, out_dir, name):
    os.makedirs(os.path.join(out_dir, "figures"), exist_ok=True)
    for ext in ("png", "pdf"):
        fig.savefig(os.path.join(out_dir, "figures", f"{name}.{ext}"), dpi=150,
                    bbox_inches="tight", metadata=METADATA[ext])
    plt.close(fig)


def plot_sweeps(out_dir):
    index_path = os.path.join(out_dir, "csv", "figures.json")
    if not os.path.exists(index_path):
        return
    with open(index_path) as f:
        index = json.load(f)
    for entry in index:
        rows = read_rows(os.path.join(out_dir, "csv", entry["csv"]))
        fig, ax = plt.subplots(figsize=(5, 3.6))
        for algorithm in dict.fromkeys(r["algorithm"] for r in rows):
            pts = sorted((float(r["axis_value"]), float(r["mean"]), float(r["ci95"]))
                         for r in rows if r["algorithm"] == algorithm)
            x = [p[0] for p in pts]
            y = [p[1] for p in pts]
            lo = [p[1] - p[2] for p in pts]
            hi = [p[1] + p[2] for p in pts]
            st = style(algorithm)
            ax.plot(x, y, **st)
            ax.fill_between(x, lo, hi, color=st.get("color"), alpha=0.2, linewidth=0)
        ax.set_xlabel(entry["xlabel"])
        ax.set_ylabel(entry["ylabel"])
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
        save(fig, out_dir, entry["name"])


def plot_training_curves(out_dir):
    path = os.path.join(out_dir, "training_curves.csv")
    if not os.path.exists(path):
        return
    rows = read_rows(path)
    if not rows:
        return
    fig, ax = plt.subplots(figsize=(5, 3.6))
    for algorithm in dict.fromkeys(r["algorithm"] for r in rows):
        by_episode = {}
        for r in rows:
            if r["algorithm"] == algorithm:
                by_episode.setdefault(int(r["episode"]), []).append(float(r["test_return"]))
        episodes = sorted(by_episode)
        means = [sum(by_episode[e]) / len(by_episode[e]) for e in episodes]
        lows = [min(by_episode[e]) for e in episodes]
        highs = [max(by_episode[e]) for e in episodes]
        st = style(algorithm)
        ax.plot(episodes, means, **{k: v for k, v in st.items() if k != "linestyle"})
        ax.fill_between(episodes, lows, highs, color=st.get("color"), alpha=0.2, linewidth=0)
    ax.set_xlabel("Training episodes")
    ax.set_ylabel("Test return (band: min-max over seeds)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    save(fig, out_dir, "training_curves")


def plot_trajectories(out_dir):
    tdir = os.path.join(out_dir, "trajectories")
    if not os.path.isdir(tdir):
        return
    colours = ["tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple", "tab:brown"]
    for name in sorted(os.listdir(tdir)):
        if not name.endswith(".json"):
            continue
        with open(os.path.join(tdir, name)) as f:
            t = json.load(f)
        algorithm = name[:-5]
        pts = t["points"]
        fig, ax = plt.subplots(figsize=(5, 5))
        for a, b in t["links"]:
            ax.plot([pts[a]["x_m"], pts[b]["x_m"]], [pts[a]["y_m"], pts[b]["y_m"]],
                    color="0.8", linewidth=1, zorder=1)
        ax.scatter([d["x_m"] for d in t["devices"]], [d["y_m"] for d in t["devices"]], s=4,
                   color="0.5", label="IoT devices", zorder=2)
        ax.scatter([p["x_m"] for p in pts[1:]], [p["y_m"] for p in pts[1:]], s=30,
                   color="black", label="trajectory points", zorder=3)
        ax.scatter([pts[0]["x_m"]], [pts[0]["y_m"]], s=120, marker="*", color="gold",
                   edgecolor="black", label="BS-MEC b", zorder=4)
        for u, path in enumerate(t["uav_paths"]):
            xs = [pts[p]["x_m"] for p in path]
            ys = [pts[p]["y_m"] for p in path]
            offset = (u - (len(t["uav_paths"]) - 1) / 2) * 12.0  # keep shared links visible
            ax.plot([x + offset for x in xs], [y + offset for y in ys], color=colours[u % 6],
                    linewidth=1.8, alpha=0.85, label=f"UAV {u + 1}", zorder=5)
            ax.scatter([xs[0] + offset], [ys[0] + offset], color=colours[u % 6], marker="s",
                       s=40, zorder=6)
        ax.set_xlim(0, t["area_m"])
        ax.set_ylim(0, t["area_m"])
        ax.set_aspect("equal")
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
        ax.set_title(f"{style(algorithm)['label']}: one test episode")
        ax.legend(fontsize=7, loc="upper right")
        save(fig, out_dir, f"trajectory_{algorithm}")


def main():
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    out_dir = sys.argv[1]
    if not os.path.isdir(out_dir):
        print(f"plot_results.py: '{out_dir}' is not a directory", file=sys.stderr)
        return 2
    plot_sweeps(out_dir)
    plot_training_curves(out_dir)
    plot_trajectories(out_dir)
    return 0


if __name__ == "__main__":
    sys.exit(main())
