#!/usr/bin/env python3
"""Offline imitation probe: can a classifier learn the teacher's actions from the agents' view?

The teacher (the planner with `--candidates` rollouts, the uavnav agent's default teacher
having 4) plays training episodes 0..N-1 of `uavnav train --seed S` (so the first
`demo_episodes` of them are exactly its demonstrations) and M test episodes of `uavnav
simulate --seed S`. A multilayer perceptron (PyTorch; 2 hidden layers) is trained by
cross-entropy, offline, on the training episodes' (observation, teacher action) pairs, with
the agents' action set as the mask; observation = the agents' `moves` features (obs_mode
"agent", without the lookahead values), optionally with every point's share of the devices.
Prints the accuracy (share of slots where the argmax is the teacher's action) on the training
slots and on the test slots, beside greedy-shaped's agreement with the teacher
(docs/agents.md, "The planner gap: what does not close it"). Needs the Python module
(build/python) and torch (Debian's python3-torch; not installed by scripts/bootstrap.sh):

    PYTHONPATH=build/python /usr/bin/python3 scripts/imitation_probe.py --seed 3 \
        --train-episodes 100 --test-episodes 20
"""
import argparse
import sys
import time

import numpy as np

import uavnav


def collect(env, teacher, greedy, train, episodes, seed, with_layout, num_points):
    obs_rows, masks, actions, greedy_actions = [], [], [], []
    for e in range(episodes):
        if train:
            obs, info = env.reset(options={"training_episode": e})
        elif e == 0:
            obs, info = env.reset(seed=seed)
        else:
            obs, info = env.reset()
        layout = np.zeros(0, np.float32)
        if with_layout:
            counts = np.bincount(np.asarray(env._core.tables()["device_point"]),
                                 minlength=num_points)[:num_points].astype(np.float32)
            layout = counts / max(1.0, float(counts.sum()))
        done = False
        while not done:
            action = teacher(env)
            obs_rows.append(np.concatenate([obs, layout]))
            masks.append(info["safe_action_mask"])
            actions.append(action)
            greedy_actions.append(greedy(env))
            obs, _, done, _, info = env.step(action)
    return (np.array(obs_rows, np.float32), np.array(masks, np.float32), np.array(actions),
            np.array(greedy_actions))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seed", type=int, default=3, help="run seed (graph and episodes)")
    parser.add_argument("--points", type=int, default=14, help="|P| (scenario.num_points)")
    parser.add_argument("--candidates", type=int, default=4, help="the teacher's candidates")
    parser.add_argument("--train-episodes", type=int, default=100, help="training episodes")
    parser.add_argument("--test-episodes", type=int, default=20, help="test episodes")
    parser.add_argument("--hidden", type=int, default=256, help="units per hidden layer")
    parser.add_argument("--epochs", type=int, default=300, help="passes over the training slots")
    parser.add_argument("--layout", action="store_true",
                        help="add every point's share of the devices to the input")
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                        help="config override, as `uavnav train --set` (repeatable)")
    args = parser.parse_args()
    for name in ("train_episodes", "test_episodes", "hidden", "epochs", "candidates"):
        if getattr(args, name) < 1:
            print(f"imitation_probe: --{name.replace('_', '-')} = {getattr(args, name)}: "
                  "must be >= 1", file=sys.stderr)
            return 2
    try:
        import torch
    except ImportError:
        print("imitation_probe: needs torch (apt-get install python3-torch)", file=sys.stderr)
        return 2
    config = [f"scenario.num_points={args.points}", f"planner.candidates={args.candidates}"]
    try:
        env = uavnav.UavRelayEnv(config=config + args.set, seed=args.seed, obs_mode="agent")
    except (ValueError, uavnav.ConfigError) as error:
        print(f"imitation_probe: {error}", file=sys.stderr)
        return 2
    teacher = uavnav.make_policy("planner", env)
    greedy = uavnav.make_policy("greedy-shaped", env)
    start = time.time()
    train = collect(env, teacher, greedy, True, args.train_episodes, args.seed, args.layout,
                    args.points)
    test = collect(env, teacher, greedy, False, args.test_episodes, args.seed, args.layout,
                   args.points)
    print(f"seed {args.seed}, |P| = {args.points}, teacher with {args.candidates} candidates: "
          f"{len(train[2])} training slots, {len(test[2])} test slots "
          f"({time.time() - start:.0f} s); greedy-shaped = teacher on "
          f"{np.mean(train[2] == train[3]):.3f} / {np.mean(test[2] == test[3]):.3f}")

    torch.manual_seed(args.seed)
    torch.set_num_threads(1)
    x_train, m_train, a_train = (torch.tensor(v) for v in train[:3])
    x_test, m_test, a_test = (torch.tensor(v) for v in test[:3])
    net = torch.nn.Sequential(
        torch.nn.Linear(x_train.shape[1], args.hidden), torch.nn.ReLU(),
        torch.nn.Linear(args.hidden, args.hidden), torch.nn.ReLU(),
        torch.nn.Linear(args.hidden, m_train.shape[1]))
    optimizer = torch.optim.Adam(net.parameters(), 1e-3)

    def logits(x, mask):
        return net(x).masked_fill(mask == 0, -1e9)

    for _ in range(args.epochs):
        order = torch.randperm(len(a_train))
        for i in range(0, len(a_train), 256):
            batch = order[i:i + 256]
            loss = torch.nn.functional.cross_entropy(logits(x_train[batch], m_train[batch]),
                                                     a_train[batch])
            optimizer.zero_grad()
            loss.backward()
            optimizer.step()
    with torch.no_grad():
        fit = (logits(x_train, m_train).argmax(1) == a_train).float().mean().item()
        held = (logits(x_test, m_test).argmax(1) == a_test).float().mean().item()
    print(f"classifier ({args.hidden} units, {args.epochs} epochs"
          f"{', with the layout' if args.layout else ''}): accuracy {fit:.3f} on the training "
          f"slots, {held:.3f} on the test slots")
    return 0


if __name__ == "__main__":
    sys.exit(main())
