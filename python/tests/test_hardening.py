"""The Python API under hostile or careless use (docs/reliability.md, second pass): one test
per class of failure, and a fuzz pass over random types, shapes, ranges and call orders with
three invariants: no crash, no hang, no silent acceptance of known-bad input. What could kill
the interpreter runs in a subprocess, so that a crash fails the test instead of the suite."""
import copy
import os
import subprocess
import sys
import textwrap
import threading

import numpy as np
import pytest

import uavnav

SMALL = {"scenario.num_points": 6, "scenario.horizon_slots": 8}


def run_python(code, timeout=120, prefix=""):
    """Runs `code` in a fresh interpreter (optionally after a shell prefix such as a ulimit);
    returns (returncode, output). A signal shows as a negative code or 128 + n."""
    env = dict(os.environ)
    command = [sys.executable, "-c", textwrap.dedent(code)]
    if prefix:
        command = ["/bin/sh", "-c", prefix + ' exec "$0" "$@"'] + command
    p = subprocess.run(command, capture_output=True, text=True, timeout=timeout, env=env)
    return p.returncode, p.stdout + p.stderr


# 1. Two threads on one VectorEnv: a clear error, never memory corruption.
def test_concurrent_use_of_one_vector_env_is_a_clear_error():
    code, out = run_python("""
        import threading, numpy as np, uavnav
        vec = uavnav.VectorEnv(64, config={"scenario.num_points": 6}, seed=1, num_threads=2)
        vec.reset()
        errors, refused = [], []
        def worker():
            for _ in range(400):
                try:
                    vec.step(np.zeros(64, dtype=np.int64))
                except RuntimeError as e:
                    assert "in use by another thread" in str(e), e
                    refused.append(1)
                except Exception as e:
                    errors.append(repr(e))
        threads = [threading.Thread(target=worker) for _ in range(3)]
        [t.start() for t in threads]
        [t.join() for t in threads]
        assert not errors, errors[:3]
        print("ok", len(refused))
    """)
    assert code == 0 and "ok" in out, out


# 2-3. Threads that cannot start: the run goes on with those it got (no abort, no hang).
def test_threads_that_cannot_start_are_skipped():
    code, out = run_python("""
        import uavnav
        # 2000 threads of 8 MiB stacks cannot fit in 2 GB of address space: some must fail.
        r = uavnav.simulate("greedy", episodes=2000, seed=1, config={"scenario.num_points": 6},
                            threads=3000)
        vec = uavnav.VectorEnv(8, config={"scenario.num_points": 6}, num_threads=1024)
        vec.reset()
        print("threads", vec.num_threads)
        print("reward", repr(r["metrics"]["cumulative_reward"]["mean"]))
    """, prefix="ulimit -v 2000000;", timeout=60)
    assert code == 0, out
    assert "going on with those" in out  # the system refused some: said, not fatal
    threads = int(out.split("threads ")[1].split()[0])
    assert 1 <= threads < 1024
    plain = uavnav.simulate("greedy", episodes=2000, seed=1, config={"scenario.num_points": 6})
    assert f"reward {plain['metrics']['cumulative_reward']['mean']!r}" in out  # same numbers


def test_a_bad_thread_count_is_refused_before_any_thread_starts():
    with pytest.raises(ValueError, match="num_threads"):
        uavnav.VectorEnv(2, num_threads=2000)


# 4. Actions that alias the env's own buffers.
def test_actions_sharing_memory_with_the_outputs_are_safe():
    """The actions are one of the env's own output arrays (info["slot"], int64, refilled by
    the very step that reads them): the env must play the values passed, as a twin env given
    copies does."""
    code, out = run_python("""
        import numpy as np, uavnav
        config = {"scenario.num_points": 6}
        vec, twin = uavnav.VectorEnv(4, config=config, seed=1), uavnav.VectorEnv(4, config=config, seed=1)
        _, info = vec.reset()
        _, twin_info = twin.reset()
        for _ in range(30):
            actions = info["slot"]                      # the env's own buffer
            assert np.shares_memory(actions, vec._core.info_arrays()["slot"])
            obs, rew, *_, info = vec.step(actions)
            obs2, rew2, *_, twin_info = twin.step(twin_info["slot"].copy())
            assert np.array_equal(obs, obs2) and np.array_equal(rew, rew2)
        try:
            vec.step(obs[:, 0])  # a float view of the env's own buffer
        except ValueError as e:
            assert "dtype float32" in str(e)
        print("ok")
    """)
    assert code == 0 and "ok" in out, out


# 7. One CI function for the project.
def test_callable_simulate_uses_the_cores_confidence_interval():
    config = {"scenario.num_points": 6, "scenario.horizon_slots": 6}
    by_name = uavnav.simulate("greedy", episodes=32, seed=3, config=config)
    env = uavnav.UavRelayEnv(config=config, seed=3)
    greedy = uavnav.make_policy("greedy", env)
    by_callable = uavnav.simulate(greedy, episodes=32, seed=3, config=config)
    for name in ("cumulative_reward", "mean_aoi"):
        assert by_callable["metrics"][name]["ci95"] == pytest.approx(
            by_name["metrics"][name]["ci95"], rel=1e-12)


# 8. A training-episode reset does not skip a test episode.
def test_training_episode_then_reset_plays_test_episode_zero():
    a = uavnav.UavRelayEnv(config=SMALL, seed=4)
    b = uavnav.UavRelayEnv(config=SMALL, seed=4)
    a.reset(options={"training_episode": 0})
    first_a, _ = a.reset()
    first_b, _ = b.reset()
    assert np.array_equal(first_a, first_b) and a.episode_seed == b.episode_seed


# 9-10, 16. Nothing truncated, wrapped or reported without its argument's name.
@pytest.mark.parametrize("call, name", [
    (lambda: uavnav.UavRelayEnv(config=SMALL, seed=2**64), "seed"),
    (lambda: uavnav.UavRelayEnv(config=SMALL, seed=-1), "seed"),
    (lambda: uavnav.UavRelayEnv(config=SMALL, seed=1.9), "seed"),
    (lambda: uavnav.UavRelayEnv(config=SMALL, seed=True), "seed"),
    (lambda: uavnav.UavRelayEnv(config=SMALL, index=2**32), "index"),
    (lambda: uavnav.VectorEnv(2**40, config=SMALL), "num_envs"),
    (lambda: uavnav.simulate("greedy", seed=1.9, config=SMALL), "seed"),
    (lambda: uavnav.simulate("greedy", seed=True, config=SMALL), "seed"),
    (lambda: uavnav.simulate(lambda e: 0, episodes=0, config=SMALL), "episodes"),
    (lambda: uavnav.simulate("greedy", episodes=2**40, config=SMALL), "episodes"),
    (lambda: uavnav.simulate("greedy", threads=-1, config=SMALL), "threads"),
    (lambda: uavnav.UavRelayEnv(config=SMALL).reset(options=1), "options"),
    (lambda: uavnav.make_policy("greedy", uavnav.UavRelayEnv(config=SMALL),
                                search_candidates=2**40), "search_candidates"),
    (lambda: uavnav.make_policy("greedy", uavnav.UavRelayEnv(config=SMALL),
                                search_candidates=1.5), "search_candidates"),
    (lambda: uavnav.simulate("greedy", episodes=2, gap="nope", config=SMALL), "gap = 'nope'"),
])
def test_bad_arguments_raise_value_errors_naming_them(call, name):
    with pytest.raises(ValueError, match=name):
        call()


def test_bad_actions_are_refused_naming_them():
    env = uavnav.UavRelayEnv(config=SMALL)
    env.reset()
    for bad in (1.99, True, 1 + 0j, 2**40, -1, "3", None):
        with pytest.raises(ValueError, match="action"):
            env.step(bad)
    vec = uavnav.VectorEnv(2, config=SMALL)
    vec.reset()
    for bad in ([1.7, 2.7], np.array([1, 2], dtype=complex), [True, False]):
        with pytest.raises(ValueError, match="actions"):
            vec.step(bad)
    with pytest.raises(ValueError, match=r"actions\[1\] = 1099511627776"):
        vec.step(np.array([0, 2**40]))
    par = uavnav.ParallelUavRelayEnv(config=SMALL, invalid_action="raise")
    _, infos = par.reset()
    bad_move = int(np.flatnonzero(infos["uav_2"]["action_mask"] == 0)[0])
    with pytest.raises(ValueError, match=r"actions\['uav_2'\]"):
        par.step({"uav_0": 0, "uav_1": 0, "uav_2": bad_move})
    while par.agents:
        par.step({a: 0 for a in par.agents})
    with pytest.raises(ValueError, match="episode is over"):
        par.step({})


# 17. Budgets that could not finish or fit are refused before they start.
def test_budgets_that_cannot_fit_or_finish_are_refused():
    with pytest.raises(MemoryError, match="num_envs = 1000000: about"):
        uavnav.VectorEnv(1_000_000)
    endless = {"scenario.num_points": 6, "scenario.horizon_slots": 100000,
               "propulsion.battery_j": 1e12, "planner.candidates": 0}
    env = uavnav.UavRelayEnv(config=endless)
    with pytest.raises(ValueError, match="an episode would take up to"):
        uavnav.make_policy("planner", env)


# 18. Copies that would share the C++ state.
def test_copies_are_refused():
    for env in (uavnav.UavRelayEnv(config=SMALL), uavnav.VectorEnv(2, config=SMALL),
                uavnav.ParallelUavRelayEnv(config=SMALL)):
        with pytest.raises(TypeError, match="cannot be"):
            copy.copy(env)
        with pytest.raises(TypeError, match="cannot be"):
            copy.deepcopy(env)


# The fuzz pass: random calls, three invariants (in a subprocess: a crash fails the test).
FUZZ = """
import math, sys, numpy as np, uavnav
rng = np.random.default_rng(int(sys.argv[1]))
BAD_VALUES = [-1, 2**64, 2**40, 1.5, float("nan"), float("inf"), True, None, "x", 1 + 1j,
              [1, 2], np.array([[1]]), np.float32(1.0), {}]
expected = (ValueError, TypeError, RuntimeError, MemoryError)
accepted_bad = []
env = uavnav.UavRelayEnv(config={"scenario.num_points": 6, "scenario.horizon_slots": 5})
vec = uavnav.VectorEnv(3, config={"scenario.num_points": 6, "scenario.horizon_slots": 5})
par = uavnav.ParallelUavRelayEnv(config={"scenario.num_points": 6, "scenario.horizon_slots": 5})
started = {"env": False, "vec": False, "par": False}
for k in range(int(sys.argv[2])):
    kind = rng.integers(9)
    bad = BAD_VALUES[rng.integers(len(BAD_VALUES))]
    try:
        if kind == 0:
            env.reset(seed=None if rng.random() < 0.5 else int(rng.integers(100)))
            started["env"] = True
        elif kind == 1:  # a valid-looking action, any order of calls
            if started["env"] and not env.unwrapped._core.terminal:
                env.step(int(rng.integers(env.action_space.n)))
        elif kind == 2:  # known bad: an action of a wrong type or range
            try:
                env.step(bad)
                accepted_bad.append(("step", repr(bad)))
            except expected:
                pass
        elif kind == 3:
            vec.reset(seed=None if rng.random() < 0.5 else [int(s) for s in rng.integers(9, size=3)])
            started["vec"] = True
        elif kind == 4:
            shape = [(3,), (2,), (3, 1), ()][rng.integers(4)]
            dtype = [np.int64, np.int32, np.uint8, np.float64, np.bool_][rng.integers(5)]
            actions = rng.integers(-2, 130, size=shape).astype(dtype)
            good = (shape == (3,) and np.dtype(dtype).kind in "iu" and started["vec"]
                    and actions.min() >= 0 and actions.max() < 125)
            try:
                vec.step(actions)
                if not good:
                    accepted_bad.append(("vec.step", shape, np.dtype(dtype).name))
            except expected:
                if good:
                    raise
        elif kind == 5:
            try:
                uavnav.UavRelayEnv(config={"scenario.num_points": bad})
                accepted_bad.append(("config", repr(bad)))
            except expected:
                pass
        elif kind == 6:
            if not par.agents:
                par.reset()
            moves = {a: int(rng.integers(5)) for a in par.agents}
            if rng.random() < 0.3 and moves:
                moves[next(iter(moves))] = bad
                try:
                    par.step(moves)
                    accepted_bad.append(("par.step", repr(bad)))
                except expected:
                    pass
            else:
                par.step(moves)
        elif kind == 7:
            try:
                vec.reset(options=bad if not isinstance(bad, dict) else {"reset_mask": bad})
                if not (bad is None or (isinstance(bad, dict))):
                    accepted_bad.append(("vec.reset options", repr(bad)))
            except expected:
                pass
        else:
            try:
                uavnav.make_policy(bad if isinstance(bad, str) else "nope", env)
                accepted_bad.append(("make_policy", repr(bad)))
            except expected:
                pass
            try:  # every BAD_VALUE is a bad count of search candidates too
                uavnav.make_policy("greedy", env, search_candidates=bad)
                accepted_bad.append(("search_candidates", repr(bad)))
            except expected:
                pass
    except expected as e:
        if kind in (0, 1, 3, 6):  # only calls in a wrong order may raise here
            if not ("reset()" in str(e) or "episode is over" in str(e) or "in use" in str(e)):
                raise
print("accepted bad:", accepted_bad)
print("FUZZ OK")
"""


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_fuzz_pass_no_crash_no_hang_no_silent_acceptance(seed):
    p = subprocess.run([sys.executable, "-c", FUZZ, str(seed), "600"], capture_output=True,
                       text=True, timeout=120, env=dict(os.environ))
    out = p.stdout + p.stderr
    assert p.returncode == 0, out[-2000:]  # no crash, no unexpected exception
    assert "FUZZ OK" in out and "accepted bad: []" in out, out[-2000:]


def test_output_arrays_cannot_be_resized_under_the_env():
    """The arrays a VectorEnv returns are its own memory: resizing one in place is refused by
    numpy, so the env never writes past a buffer that the caller shrank."""
    vec = uavnav.VectorEnv(4, config=SMALL, seed=1)
    obs, info = vec.reset()
    for array in (obs, info["action_mask"], info["slot"]):
        with pytest.raises(ValueError, match="does not own its data"):
            array.resize((1,), refcheck=False)
    obs, rewards, *_ = vec.step(np.zeros(4, dtype=np.int64))
    assert obs.shape[0] == 4 and rewards.shape == (4,)


def test_a_vector_env_past_the_memory_limit_is_a_memory_error():
    code, out = run_python("""
        import uavnav
        try:
            uavnav.VectorEnv(300000)
            print("accepted")
        except MemoryError as e:
            print("MemoryError:", e)
    """, prefix="ulimit -v 4194304;", timeout=60)
    assert code == 0 and "MemoryError: num_envs = 300000" in out, out
