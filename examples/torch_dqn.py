#!/usr/bin/env python3
"""A PyTorch DQN on uavnav's vector environment, printed beside uavnav's baselines on the same
test episodes (docs/python.md, "Examples").

The learner is examples/cleanrl_dqn.py's (masked epsilon-greedy, replay, Double DQN targets,
target network), here on uavnav.VectorEnv directly, so Gymnasium is not needed. Its default
budget is about a minute of CPU on one core. It then plays the test episodes of `--seed`
(disjoint from its training episodes) and prints its mean reward with a 95% CI beside
random-safe, greedy and greedy-shaped, and beside a trained uavnav agent with --uavnav-model
DIR (`uavnav train --algo uavnav --points P --seed S --out DIR`): gaps are
100 (mean_A - mean_B) / |mean_B| of the paired means (docs/protocol.md). Needs Debian's
python3-torch.

    PYTHONPATH=build/python /usr/bin/python3 examples/torch_dqn.py
"""
import argparse
import math
import pathlib
import sys
import time

import numpy as np
import torch

import uavnav

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from cleanrl_dqn import Hyper, evaluate_episodes, hyper, train  # noqa: E402


def summary(values):
    values = np.asarray(values, dtype=float)
    n = len(values)
    sd = float(values.std(ddof=1)) if n > 1 else 0.0
    t = 1.96 if n > 30 else [12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262,
                            2.228, 2.201, 2.179, 2.160, 2.145, 2.131, 2.120, 2.110, 2.101,
                            2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056, 2.052,
                            2.048, 2.045, 2.042][max(0, n - 2)]
    return float(values.mean()), t * sd / math.sqrt(n) if n > 1 else 0.0


def baseline_returns(spec, config, seed, episodes):
    """Per-episode rewards of a uavnav policy on the test episodes of `seed`."""
    env = uavnav.UavRelayEnv(config=config, seed=seed)
    policy = uavnav.make_policy(spec, env)
    out = []
    for k in range(episodes):
        env.reset(seed=seed) if k == 0 else env.reset()
        done = False
        while not done:
            _, _, done, _, _ = env.step(policy(env))
        out.append(env.metrics()["cumulative_reward"])
    return out, policy.name


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--points", type=int, default=10)
    ap.add_argument("--envs", type=int, default=16)
    ap.add_argument("--steps", type=int, default=Hyper.total_steps,
                    help="env steps of training, all envs together")
    ap.add_argument("--test-episodes", type=int, default=50)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--uavnav-model", metavar="DIR", help="a `uavnav train --algo uavnav` model "
                    "of the same --points and --seed, shown beside")
    ap.add_argument("--hp", action="append", default=[], metavar="NAME=VALUE")
    args = ap.parse_args()
    torch.set_num_threads(1)
    config = {"scenario.num_points": args.points}
    # Training episodes: the stream of reset seed --seed + 1 (env i: index i); the test
    # episodes are those of `uavnav simulate --seed S` (reset seed S, index 0).
    vec = uavnav.VectorEnv(args.envs, config=config, seed=args.seed, obs_mode="agent",
                           copy=True)
    hp = hyper(args.hp, total_steps=args.steps,
               learning_starts=min(Hyper.learning_starts, args.steps // 4))
    t0 = time.process_time()
    q = train(vec, hp, seed=args.seed + 1, log=None)
    cpu_s = time.process_time() - t0
    test_env = uavnav.UavRelayEnv(config=config, seed=args.seed, obs_mode="agent", mask="safe")
    rows = {"torch-dqn": evaluate_episodes(test_env, q, args.test_episodes, args.seed)}
    for spec in ["random-safe", "greedy", "greedy-shaped"] + (
            [args.uavnav_model] if args.uavnav_model else []):
        returns, name = baseline_returns(spec, config, args.seed, args.test_episodes)
        rows["uavnav agent" if spec == args.uavnav_model else name] = returns
    print(f"|P| = {args.points}: torch-dqn trained {args.steps} env steps in {cpu_s:.0f} CPU-s; "
          f"{args.test_episodes} test episodes of seed {args.seed}")
    ours = np.asarray(rows["torch-dqn"])
    for name, returns in rows.items():
        mean, ci = summary(returns)
        line = f"  {name:14s} reward {mean:8.3f} ± {ci:.3f}"
        if name != "torch-dqn":
            diff_mean, diff_ci = summary(ours - np.asarray(returns))
            scale = 100.0 / abs(mean) if mean else float("nan")
            line += (f"   torch-dqn - {name}: {diff_mean:+.3f} ± {diff_ci:.3f} "
                     f"({diff_mean * scale:+.1f} % ± {diff_ci * scale:.1f} %)")
        print(line)
    if not args.uavnav_model:
        print("  (uavnav agent: train one with `uavnav train --algo uavnav --points "
              f"{args.points} --seed {args.seed} --out DIR` and pass --uavnav-model DIR)")


if __name__ == "__main__":
    main()
