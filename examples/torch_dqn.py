#!/usr/bin/env python3
"""A small PyTorch DQN on uavnav's vector environment, evaluated next to greedy (docs/python.md).

A real client of the Python API: masked epsilon-greedy acting on a VectorEnv (next-step
autoreset), a replay memory of transitions, a target network, Huber loss on the masked
one-step target. Needs Debian's python3-torch. Prints the trained policy's
test metrics beside greedy's on the same test episodes.

    PYTHONPATH=build/python /usr/bin/python3 examples/torch_dqn.py --steps 20000
"""
import argparse

import numpy as np
import torch
from torch import nn

import uavnav


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--points", type=int, default=10)
    ap.add_argument("--envs", type=int, default=32)
    ap.add_argument("--steps", type=int, default=20000, help="env steps of training (all envs)")
    ap.add_argument("--test-episodes", type=int, default=20)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--threads", type=int, default=1, help="torch and VectorEnv threads")
    args = ap.parse_args()
    torch.set_num_threads(args.threads)
    torch.manual_seed(args.seed)
    rng = np.random.default_rng(args.seed)
    config = {"scenario.num_points": args.points}
    vec = uavnav.VectorEnv(args.envs, config=config, seed=args.seed, obs_mode="agent",
                           num_threads=args.threads)
    n_obs, n_act = vec.single_observation_space.shape[0], vec.single_action_space.n
    q = nn.Sequential(nn.Linear(n_obs, 128), nn.ReLU(), nn.Linear(128, 128), nn.ReLU(),
                      nn.Linear(128, n_act))
    target = nn.Sequential(nn.Linear(n_obs, 128), nn.ReLU(), nn.Linear(128, 128), nn.ReLU(),
                           nn.Linear(128, n_act))
    target.load_state_dict(q.state_dict())
    opt = torch.optim.Adam(q.parameters(), lr=5e-4)
    cap = 50000
    buf_o = np.zeros((cap, n_obs), np.float32)
    buf_a = np.zeros(cap, np.int64)
    buf_r = np.zeros(cap, np.float32)
    buf_o2 = np.zeros((cap, n_obs), np.float32)
    buf_m2 = np.zeros((cap, n_act), np.bool_)
    buf_d = np.zeros(cap, np.float32)
    size = ptr = 0
    gamma = 0.9
    obs, info = vec.reset()
    masks = info["action_mask"].astype(bool)
    fresh = np.zeros(args.envs, bool)  # the step that resets an env is not a transition
    batches = max(1, args.steps // args.envs)
    for k in range(batches):
        eps = max(0.05, 1.0 - k / (0.6 * batches))
        with torch.no_grad():
            qv = q(torch.from_numpy(obs)).numpy()
        qv[~masks] = -np.inf
        greedy_a = qv.argmax(axis=1)
        random_a = (masks * rng.random(masks.shape)).argmax(axis=1)
        acts = np.where(rng.random(args.envs) < eps, random_a, greedy_a)
        obs2, rew, term, trunc, info = vec.step(acts)
        masks2 = info["action_mask"].astype(bool)
        for i in np.flatnonzero(~fresh):
            buf_o[ptr], buf_a[ptr], buf_r[ptr] = obs[i], acts[i], rew[i]
            buf_o2[ptr], buf_m2[ptr], buf_d[ptr] = obs2[i], masks2[i], float(term[i])
            ptr = (ptr + 1) % cap
            size = min(size + 1, cap)
        fresh = term | trunc
        obs, masks = obs2, masks2
        if size >= 256:
            idx = rng.integers(size, size=64)
            o, a = torch.from_numpy(buf_o[idx]), torch.from_numpy(buf_a[idx])
            with torch.no_grad():
                nq = target(torch.from_numpy(buf_o2[idx]))
                nq[~torch.from_numpy(buf_m2[idx])] = -1e9
                y = torch.from_numpy(buf_r[idx]) + gamma * (1 - torch.from_numpy(buf_d[idx])) * nq.max(1).values
            loss = nn.functional.smooth_l1_loss(q(o).gather(1, a[:, None]).squeeze(1), y)
            opt.zero_grad()
            loss.backward()
            opt.step()
        if k % 100 == 0:
            target.load_state_dict(q.state_dict())

    def torch_policy(e):
        o = e._last_obs
        with torch.no_grad():
            qv = q(torch.from_numpy(o)).numpy()
        qv[e.action_masks() == 0] = -np.inf
        return int(qv.argmax())

    # The test env keeps its last observation for the policy.
    class Tracking(uavnav.UavRelayEnv):
        def reset(self, seed=None, options=None):
            o, i = super().reset(seed=seed, options=options)
            self._last_obs = o
            return o, i

        def step(self, action):
            out = super().step(action)
            self._last_obs = out[0]
            return out

    results = {}
    for name in ("torch-dqn", "greedy"):
        e = Tracking(config=config, seed=args.seed, obs_mode="agent")
        policy = torch_policy if name == "torch-dqn" else uavnav.make_policy("greedy", e)
        totals = []
        for ep in range(args.test_episodes):
            e.reset(seed=args.seed) if ep == 0 else e.reset()
            done = False
            while not done:
                _, _, done, _, _ = e.step(policy(e))
            totals.append(e.metrics()["cumulative_reward"])
        results[name] = (float(np.mean(totals)), float(np.std(totals, ddof=1)) if len(totals) > 1 else 0.0)
    print(f"|P| = {args.points}, {args.steps} training steps, {args.test_episodes} test episodes "
          f"(seed {args.seed}):")
    for name, (mean, sd) in results.items():
        print(f"  {name:10s} cumulative reward {mean:8.3f} (sd {sd:.3f})")


if __name__ == "__main__":
    main()
