#!/usr/bin/env python3
"""Env steps/s through Python (README, docs/python.md), in one process, one thread:
the C++ step loop alone, a NumPy implementation of the same slot (bench/numpy_env.py, checked
against the C++ env first), the single env stepped from Python, and the vector env at 1, 64
and 256 envs. Uniform random valid joint actions everywhere. From Python they are drawn two
ways: argmax of mask x uniform noise (125 draws per env step), and one uniform move per UAV
among its legal ones (3 draws, as the NumPy loop draws them). The paper's scenario (|P| = 14,
3 UAVs, 100 devices). Each row is its best of --repeats interleaved rounds.

    PYTHONPATH=build/python /usr/bin/python3 bench/python_bench.py
"""
import argparse
import time

import numpy as np

import numpy_env
import uavnav
from uavnav import _uavnav


def single_env(steps):
    env = uavnav.UavRelayEnv(seed=1)
    rng = np.random.default_rng(1)
    _, info = env.reset()
    t0 = time.perf_counter()
    for _ in range(steps):
        a = int(np.argmax(info["action_mask"] * rng.random(env.action_space.n)))
        _, _, done, _, info = env.step(a)
        if done:
            _, info = env.reset()
    return steps / (time.perf_counter() - t0)


def vector_env(num_envs, batches):
    vec = uavnav.VectorEnv(num_envs, seed=1, num_threads=1, mask="valid")
    rng = np.random.default_rng(1)
    _, info = vec.reset()
    noise = np.empty(info["action_mask"].shape)
    t0 = time.perf_counter()
    for _ in range(batches):
        rng.random(out=noise)
        noise *= info["action_mask"]
        actions = noise.argmax(axis=1)
        _, _, _, _, info = vec.step(actions)
    return num_envs * batches / (time.perf_counter() - t0)


def vector_env_per_uav(num_envs, batches):
    """The same uniform valid joint actions, drawn as the NumPy loop draws them: one uniform
    move per UAV among its legal ones. The joint mask is a product over the UAVs, so UAV u's
    legal moves are the d with mask[d * M**u] set (the others staying is always legal)."""
    vec = uavnav.VectorEnv(num_envs, seed=1, num_threads=1, mask="valid")
    rng = np.random.default_rng(1)
    _, info = vec.reset()
    num_uavs, moves = vec.num_uavs, vec.moves_per_uav
    columns = np.array([[d * moves ** u for d in range(moves)] for u in range(num_uavs)])
    place = moves ** np.arange(num_uavs)
    u01 = np.empty((num_envs, num_uavs))
    t0 = time.perf_counter()
    for _ in range(batches):
        legal = info["action_mask"][:, columns].sum(axis=2)  # [N, U] legal moves per UAV
        rng.random(out=u01)
        actions = ((u01 * legal).astype(np.int64) * place).sum(axis=1)
        _, _, _, _, info = vec.step(actions)
    return num_envs * batches / (time.perf_counter() - t0)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=200000, help="env steps per measurement")
    ap.add_argument("--repeats", type=int, default=5,
                    help="rounds; each row reports its best round (the least disturbed one)")
    args = ap.parse_args()
    n = args.steps
    numpy_env.check()  # the NumPy slot must give the C++ env's rewards before it is timed
    rows = [("C++ step loop (random valid actions)",
             lambda: _uavnav.cpp_steps_per_second("", [], 1, n)),
            ("NumPy implementation, single env (bench/numpy_env.py)",
             lambda: numpy_env.steps_per_second(max(1000, n // 100))),
            ("single env from Python (UavRelayEnv.step)", lambda: single_env(n // 10))]
    for envs in (1, 64, 256):
        rows.append((f"VectorEnv, {envs} envs, 1 thread, argmax(mask x noise)",
                     lambda envs=envs: vector_env(envs, max(1, n // envs))))
    for envs in (64, 256):
        rows.append((f"VectorEnv, {envs} envs, 1 thread, per-UAV moves",
                     lambda envs=envs: vector_env_per_uav(envs, max(1, n // envs))))
    # Rounds interleave the rows, so a slow spell of the machine hits every row alike.
    best = [0.0] * len(rows)
    for _ in range(max(1, args.repeats)):
        for k, (_, measure) in enumerate(rows):
            best[k] = max(best[k], measure())
    cpp, numpy_rate = best[0], best[1]
    print("| loop | env steps/s | vs the C++ loop | vs the NumPy loop |")
    print("|---|---|---|---|")
    for (name, _), rate in zip(rows, best):
        print(f"| {name} | {rate:,.0f} | {rate / cpp:.2f} | {rate / numpy_rate:.0f}x |")


if __name__ == "__main__":
    main()
