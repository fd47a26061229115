#!/usr/bin/env python3
"""A single-file DQN with action masking, written against Gymnasium's API only (in the style
of CleanRL's dqn.py): nothing of uavnav is imported, the environment comes from
gymnasium.make_vec("uavnav:uavnav/UavRelay-v0") (the "uavnav:" prefix imports the package,
which registers the id). Needs Gymnasium and PyTorch (Debian's python3-torch).

The loop: masked epsilon-greedy over info["action_mask"] on a vector env with next-step
autoreset (the step that resets an env is not a transition), a replay buffer, Double DQN
targets masked by the next state's mask, a Huber loss and a periodically copied target
network. train() works on any Gymnasium vector env whose info has "action_mask";
examples/torch_dqn.py uses it with uavnav's baselines beside it.

    PYTHONPATH=build/python:../shared/vendor/python /usr/bin/python3 examples/cleanrl_dqn.py
"""
import argparse
import time
from dataclasses import dataclass

import numpy as np
import torch
from torch import nn


@dataclass
class Hyper:
    total_steps: int = 150_000   # env steps, all envs together (about a minute of CPU)
    learning_starts: int = 2_000
    buffer_size: int = 100_000
    batch_size: int = 64
    gamma: float = 0.7           # the paper's (Table II)
    learning_rate: float = 1e-3
    train_every: int = 16        # env steps (all envs) per gradient step
    target_every: int = 500      # gradient steps per target-network copy
    eps_start: float = 1.0
    eps_end: float = 0.02
    eps_fraction: float = 0.5    # of total_steps
    hidden: int = 128


def q_network(n_obs, n_act, hidden):
    return nn.Sequential(nn.Linear(n_obs, hidden), nn.ReLU(), nn.Linear(hidden, hidden),
                         nn.ReLU(), nn.Linear(hidden, n_act))


def masked_argmax(q_values, mask):
    q_values = q_values.copy()
    q_values[mask == 0] = -np.inf
    return q_values.argmax(axis=-1)


def train(envs, hp, seed, log=print):
    """Trains a Q-network on `envs` (a Gymnasium vector env with info["action_mask"]);
    returns it, with its count of gradient steps as .gradient_steps. The budget is
    hp.total_steps env steps."""
    rng = np.random.default_rng(seed)
    torch.manual_seed(seed)
    n = envs.num_envs
    n_obs = envs.single_observation_space.shape[0]
    n_act = envs.single_action_space.n
    q, target = q_network(n_obs, n_act, hp.hidden), q_network(n_obs, n_act, hp.hidden)
    target.load_state_dict(q.state_dict())
    opt = torch.optim.Adam(q.parameters(), lr=hp.learning_rate)
    cap = hp.buffer_size
    buf_o = np.zeros((cap, n_obs), np.float32)
    buf_o2 = np.zeros((cap, n_obs), np.float32)
    buf_a = np.zeros(cap, np.int64)
    buf_r = np.zeros(cap, np.float32)
    buf_d = np.zeros(cap, np.float32)
    buf_m2 = np.zeros((cap, n_act), np.bool_)
    size = ptr = updates = 0
    obs, info = envs.reset(seed=seed)
    obs, mask = np.array(obs), np.array(info["action_mask"])
    resetting = np.zeros(n, bool)  # next-step autoreset: that step is not a transition
    returns, episode_return = [], np.zeros(n)
    t0 = time.time()
    for step in range(0, hp.total_steps, n):
        eps = max(hp.eps_end, hp.eps_start - (hp.eps_start - hp.eps_end) * step /
                  (hp.eps_fraction * hp.total_steps))
        with torch.no_grad():
            greedy = masked_argmax(q(torch.from_numpy(obs)).numpy(), mask)
        explore = (mask * rng.random(mask.shape)).argmax(axis=1)  # uniform over the mask
        actions = np.where(rng.random(n) < eps, explore, greedy)
        obs2, rewards, terminated, truncated, info = envs.step(actions)
        obs2, mask2 = np.array(obs2), np.array(info["action_mask"])
        for i in np.flatnonzero(~resetting):
            buf_o[ptr], buf_a[ptr], buf_r[ptr] = obs[i], actions[i], rewards[i]
            buf_o2[ptr], buf_m2[ptr], buf_d[ptr] = obs2[i], mask2[i] > 0, float(terminated[i])
            ptr, size = (ptr + 1) % cap, min(size + 1, cap)
            episode_return[i] += rewards[i]
        done = terminated | truncated
        returns += list(episode_return[done])
        episode_return[done] = 0.0
        resetting = done
        obs, mask = obs2, mask2
        if size < hp.learning_starts or (step // n) % max(1, hp.train_every // n):
            continue
        idx = rng.integers(size, size=hp.batch_size)
        o2 = torch.from_numpy(buf_o2[idx])
        m2 = torch.from_numpy(buf_m2[idx])
        with torch.no_grad():  # Double DQN: the online net picks, the target net scores
            pick = q(o2).masked_fill(~m2, -1e9).argmax(dim=1, keepdim=True)
            next_q = target(o2).gather(1, pick).squeeze(1)
            y = torch.from_numpy(buf_r[idx]) + hp.gamma * (1 - torch.from_numpy(buf_d[idx])) * next_q
        chosen = q(torch.from_numpy(buf_o[idx])).gather(1, torch.from_numpy(buf_a[idx])[:, None])
        loss = nn.functional.smooth_l1_loss(chosen.squeeze(1), y)
        opt.zero_grad()
        loss.backward()
        opt.step()
        updates += 1
        if updates % hp.target_every == 0:
            target.load_state_dict(q.state_dict())
            if log and returns:
                log(f"step {step + n:7d}  eps {eps:.2f}  updates {updates:6d}  "
                    f"return (last 50) {np.mean(returns[-50:]):8.3f}  {time.time() - t0:5.1f} s")
    q.gradient_steps = updates
    return q


def evaluate_episodes(env, q, episodes, seed):
    """The episode returns of the greedy masked policy on `env` (one env), from reset(seed)."""
    totals = []
    for k in range(episodes):
        obs, info = env.reset(seed=seed) if k == 0 else env.reset()
        done, total = False, 0.0
        while not done:
            with torch.no_grad():
                qv = q(torch.from_numpy(np.asarray(obs, np.float32))).numpy()
            obs, reward, terminated, truncated, info = env.step(
                int(masked_argmax(qv, info["action_mask"])))
            total += reward
            done = terminated or truncated
        totals.append(total)
    return totals


def hyper(assignments, **base):
    """Hyper from NAME=VALUE strings over `base`; SystemExit naming a bad one."""
    hp = Hyper(**base)
    for item in assignments:
        name, _, value = item.partition("=")
        if name not in Hyper.__dataclass_fields__:
            raise SystemExit(f"--hp {item}: no hyperparameter {name!r} "
                             f"(known: {', '.join(Hyper.__dataclass_fields__)})")
        kind = type(getattr(hp, name))
        try:
            setattr(hp, name, kind(value))
        except ValueError:
            raise SystemExit(f"--hp {item}: {kind.__name__} expected") from None
    return hp


def main():
    import gymnasium as gym

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=Hyper.total_steps)
    ap.add_argument("--envs", type=int, default=16)
    ap.add_argument("--points", type=int, default=10)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--test-episodes", type=int, default=20)
    ap.add_argument("--vectorization", default="vector_entry_point",
                    choices=["vector_entry_point", "sync", "async"])
    ap.add_argument("--hp", action="append", default=[], metavar="NAME=VALUE",
                    help="a hyperparameter of Hyper (repeatable), e.g. --hp gamma=0.9")
    args = ap.parse_args()
    torch.set_num_threads(1)
    kwargs = {"config": {"scenario.num_points": args.points}, "seed": args.seed,
              "obs_mode": "agent", "mask": "safe"}
    envs = gym.make_vec("uavnav:uavnav/UavRelay-v0", num_envs=args.envs,
                        vectorization_mode=args.vectorization, **kwargs)
    hp = hyper(args.hp, total_steps=args.steps,
               learning_starts=min(Hyper.learning_starts, args.steps // 4))
    # Training episodes from another reset seed than the test episodes below.
    q = train(envs, hp, seed=args.seed + 1)
    returns = evaluate_episodes(gym.make("uavnav:uavnav/UavRelay-v0", **kwargs), q,
                                args.test_episodes, seed=args.seed)
    print(f"RESULT cleanrl-dqn return {np.mean(returns):.3f} (sd {np.std(returns):.3f}) over "
          f"{args.test_episodes} test episodes, {args.steps} training steps, "
          f"{q.gradient_steps} gradient steps")


if __name__ == "__main__":
    main()
