#!/usr/bin/env python3
"""How often a policy picks the planner's action on the planner's own trajectories.

The planner (docs/planner.md, its `[planner]` defaults) plays N test episodes of `--seed`'s
graph, exactly those of `uavnav simulate --policy planner --seed S`; with `--on train`, the
first N training episodes of `uavnav train --seed S` instead (the teacher played the first
`demo_episodes` of them, so with `--set planner.candidates=C`, C the teacher's candidates, it
replays the demonstrations themselves). In every slot each policy given (a baseline name or a
model directory of `uavnav train`, trained with the same seed) is asked for its action on the
planner's state, and the planner's action is played. Prints, per policy, the share of slots
in which its joint action equals the planner's and the share of (slot, UAV) pairs in which its
move does (docs/agents.md, "The planner gap: what does not close it"). Meant for policies that
decide from the state alone (the greedy family, trained models); a policy that follows its own
plan (patrol, another planner) is asked on states it did not lead to. Needs the Python module
(build/python):

    PYTHONPATH=build/python /usr/bin/python3 scripts/planner_agreement.py --seed 3 \
        --episodes 20 greedy-shaped /tmp/model_seed3
"""
import argparse
import sys

import uavnav


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("policies", nargs="+", help="baseline names or model directories")
    parser.add_argument("--seed", type=int, default=1, help="run seed (graph and test episodes)")
    parser.add_argument("--episodes", type=int, default=20, help="episodes (>= 1)")
    parser.add_argument("--points", type=int, default=14, help="|P| (scenario.num_points)")
    parser.add_argument("--on", choices=("test", "train"), default="test",
                        help="test episodes (as uavnav simulate) or training episodes 0..N-1")
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                        help="config override, as `uavnav simulate --set` (repeatable)")
    args = parser.parse_args()
    if args.episodes < 1:
        print(f"planner_agreement: --episodes = {args.episodes}: must be >= 1", file=sys.stderr)
        return 2
    overrides = [f"scenario.num_points={args.points}"] + args.set
    try:
        env = uavnav.UavRelayEnv(config=overrides, seed=args.seed)
        planner = uavnav.make_policy("planner", env)
        policies = [uavnav.make_policy(spec, env) for spec in args.policies]
    except (ValueError, uavnav.ConfigError, uavnav.InputError) as error:
        print(f"planner_agreement: {error}", file=sys.stderr)
        return 2
    moves_per_uav, num_uavs = env.moves_per_uav, env.num_uavs

    def moves(action):
        return [(action // moves_per_uav**u) % moves_per_uav for u in range(num_uavs)]

    joint = [0] * len(policies)
    per_uav = [0] * len(policies)
    slots = 0
    planner_return = 0.0
    for episode in range(args.episodes):
        if args.on == "train":
            env.reset(options={"training_episode": episode})
        elif episode == 0:
            env.reset(seed=args.seed)
        else:
            env.reset()
        done = False
        while not done:
            chosen = planner(env)
            for k, policy in enumerate(policies):
                action = policy(env)
                joint[k] += action == chosen
                per_uav[k] += sum(a == b for a, b in zip(moves(action), moves(chosen)))
            slots += 1
            _, reward, done, _, _ = env.step(chosen)
            planner_return += reward
    print(f"seed {args.seed}, |P| = {args.points}, {args.episodes} {args.on} episodes, "
          f"{slots} slots; planner's mean return {planner_return / args.episodes:.2f}")
    print("| policy | joint action = planner's | UAV move = planner's |")
    print("|---|---|---|")
    for k, spec in enumerate(args.policies):
        print(f"| {spec} | {joint[k] / slots:.3f} | {per_uav[k] / (slots * num_uavs):.3f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
