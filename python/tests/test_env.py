"""The Python API against the command line and against itself (docs/python.md)."""
import csv
import json
import os
import pathlib
import resource
import subprocess
import sys

import numpy as np
import pytest

import uavnav

CLI = os.environ.get("UAVNAV_CLI", str(pathlib.Path(__file__).resolve().parents[2] / "build" / "uavnav"))
SMALL = {"scenario.num_points": 8, "scenario.horizon_slots": 20}


def cli_json(*args):
    out = subprocess.run([CLI, *args, "--json"], check=True, capture_output=True, text=True).stdout
    return json.loads(out)


def test_spaces_and_gymnasium_signatures():
    env = uavnav.UavRelayEnv(config=SMALL, seed=3)
    assert env.action_space.n == 125
    assert env.observation_space.shape[0] > 0
    assert env.observation_space.dtype == np.float32
    obs, info = env.reset()
    assert obs.shape == env.observation_space.shape and obs.dtype == np.float32
    assert np.all(obs >= 0) and np.all(obs <= 1)
    assert info["action_mask"].shape == (125,) and info["action_mask"].dtype == np.int8
    a = int(np.flatnonzero(info["safe_action_mask"])[0])
    obs, reward, terminated, truncated, info = env.step(a)
    assert isinstance(reward, float) and terminated is False and truncated is False
    for key in ("ee_bit_per_j", "mean_aoi", "trajectory_violated", "energy_violated",
                "aoi_violated", "coverage_violated", "action_mask"):
        assert key in info
    assert env.render().shape == (256, 256, 3)


def test_greedy_from_python_equals_uavnav_simulate_json():
    """The same seed gives the same trajectory and metrics as `uavnav simulate --json`."""
    config = ["scenario.num_points=10", "scenario.horizon_slots=30"]
    want = cli_json("simulate", "--policy", "greedy", "--episodes", "3", "--seed", "5",
                    "--set", config[0], "--set", config[1])
    # 1. Through the C++ simulate: the very same JSON.
    got = uavnav.simulate("greedy", episodes=3, seed=5, config=config)
    assert got == want
    assert uavnav.simulate("greedy", episodes=3, seed=5, config=config, threads=2) == want
    # 2. Stepped from Python with the greedy callable: the same per-metric means.
    env = uavnav.UavRelayEnv(config=config, seed=5)
    greedy = uavnav.make_policy("greedy", env)
    mine = uavnav.simulate(greedy, episodes=3, seed=5, config=config)
    for name, value in want["metrics"].items():
        assert mine["metrics"][name]["mean"] == pytest.approx(value["mean"], rel=1e-12, abs=1e-12), name


def test_same_seed_same_trajectory_other_seed_other():
    def actions(seed):
        env = uavnav.UavRelayEnv(config=SMALL, seed=seed)
        policy = uavnav.make_policy("random-safe", env)
        env.reset()
        out, done = [], False
        while not done:
            a = policy(env)
            out.append(a)
            _, _, done, _, _ = env.step(a)
        return out, env.metrics()

    a1, m1 = actions(7)
    a2, m2 = actions(7)
    a3, _ = actions(8)
    assert a1 == a2 and m1 == m2
    assert a1 != a3


def test_vector_env_equals_single_envs_stepped_by_hand_for_any_thread_count():
    n, steps = 6, 45  # crosses an episode end (T = 20): autoreset included
    rng = np.random.default_rng(0)
    choices = rng.random((steps, n))
    results = []
    for threads in (1, 3):
        vec = uavnav.VectorEnv(n, config=SMALL, seed=11, num_threads=threads, mask="valid")
        obs, info = vec.reset()
        trace = [obs.copy()]
        for k in range(steps):
            masks = info["action_mask"]
            acts = np.array([np.flatnonzero(masks[i])[int(choices[k, i] * masks[i].sum())]
                             for i in range(n)])
            obs, rew, term, trunc, info = vec.step(acts)
            trace.append((obs.copy(), rew.copy(), term.copy(), trunc.copy(), acts))
        results.append(trace)
    # Threads do not change a bit.
    for a, b in zip(results[0][1:], results[1][1:]):
        for x, y in zip(a, b):
            assert np.array_equal(x, y)
    # Env i is UavRelayEnv(seed, index=i), with next-step autoreset.
    for i in range(n):
        env = uavnav.UavRelayEnv(config=SMALL, seed=11, index=i)
        obs, _ = env.reset()
        assert np.array_equal(obs, results[0][0][i])
        done = False
        for k in range(steps):
            v_obs, v_rew, v_term, v_trunc, acts = results[0][k + 1]
            if done:
                obs, _ = env.reset()
                assert v_rew[i] == 0.0 and not v_term[i]
                done = False
            else:
                obs, rew, done, trunc, _ = env.step(int(acts[i]))
                assert v_rew[i] == rew and v_term[i] == done and v_trunc[i] == trunc
            assert np.array_equal(v_obs[i], obs)


def test_masks_and_autoreset():
    vec = uavnav.VectorEnv(2, config={"scenario.num_points": 6, "scenario.horizon_slots": 3},
                           seed=2)
    obs, info = vec.reset()
    masks = info["action_mask"]
    assert masks.shape == (2, 125) and masks[:, 0].all()  # staying is always valid
    for _ in range(3):
        obs, rew, term, trunc, info = vec.step(np.zeros(2, dtype=np.int64))
    assert term.all()
    obs, rew, term, trunc, info = vec.step(np.zeros(2, dtype=np.int64))  # the reset step
    assert not term.any() and np.all(rew == 0.0)
    # Every action the valid mask refuses is refused with invalid_action="raise" (out-of-range
    # ones always), and every one it allows is taken; the default mask (safe) is a subset of it.
    valid = uavnav.VectorEnv(2, config={"scenario.num_points": 6, "scenario.horizon_slots": 3},
                             seed=2, mask="valid", invalid_action="raise")
    _, valid_info = valid.reset()
    assert np.all(valid_info["action_mask"] >= vec.reset(seed=2)[1]["action_mask"])
    allowed = valid_info["action_mask"][1]
    for a in list(np.flatnonzero(allowed == 0)) + [-1, 125, 2**40]:
        with pytest.raises(ValueError, match=r"actions\[1\]"):
            valid.step(np.array([0, a], dtype=np.int64))
    for a in [-1, 125, 2**40]:  # outside the action space: refused under either rule
        with pytest.raises(ValueError, match=r"actions\[1\].*outside the action space"):
            vec.step(np.array([0, a], dtype=np.int64))
    for a in np.flatnonzero(allowed):
        valid.reset(seed=2)
        valid.step(np.array([0, a], dtype=np.int64))


def test_bad_arguments_raise_value_error_naming_the_key():
    with pytest.raises(ValueError, match="scenario.num_points"):
        uavnav.UavRelayEnv(config={"scenario.num_points": 1})
    with pytest.raises(ValueError, match="scenario.no_such_key"):
        uavnav.UavRelayEnv(config={"scenario.no_such_key": 1})
    with pytest.raises(ValueError, match="obs_mode"):
        uavnav.UavRelayEnv(obs_mode="pixels")
    with pytest.raises(ValueError, match="seed"):
        uavnav.UavRelayEnv(seed=-1)
    with pytest.raises(ValueError, match="num_envs"):
        uavnav.VectorEnv(0)
    with pytest.raises(ValueError, match="mask"):
        uavnav.VectorEnv(2, mask="some")
    env = uavnav.UavRelayEnv(config=SMALL, invalid_action="raise")
    _, info = env.reset()
    invalid = int(np.flatnonzero(info["action_mask"] == 0)[0])
    with pytest.raises(ValueError, match=f"action = {invalid} "):
        env.step(invalid)
    with pytest.raises(ValueError, match="invalid_action = 'skip'"):
        uavnav.UavRelayEnv(config=SMALL, invalid_action="skip")
    with pytest.raises(ValueError, match="policy 'nope'"):
        uavnav.make_policy("nope", env)
    with pytest.raises(ValueError, match="scenario.num_uavs = 3"):
        uavnav.simulate("greedy", episodes=1, gap="oracle")


def test_observation_modes():
    env = uavnav.UavRelayEnv(config=SMALL, obs_mode="agent")
    rich = uavnav.UavRelayEnv(config=SMALL)
    paper = uavnav.UavRelayEnv(config=dict(SMALL, **{"mdp.observation": "paper"}))
    sizes = [e.observation_space.shape[0] for e in (paper, rich, env)]
    assert sizes[0] < sizes[1] < sizes[2]
    for e in (paper, rich, env):
        obs, _ = e.reset()
        assert obs.shape[0] == e.observation_space.shape[0]


def test_parallel_multi_agent_view():
    par = uavnav.ParallelUavRelayEnv(config=SMALL, seed=4)
    obs, infos = par.reset()
    assert par.agents == ["uav_0", "uav_1", "uav_2"]
    assert set(obs) == set(par.agents)
    steps = 0
    while par.agents:
        moves = {a: int(np.flatnonzero(infos[a]["action_mask"])[-1]) for a in par.agents}
        obs, rewards, terms, truncs, infos = par.step(moves)
        assert len(set(rewards.values())) == 1  # the team's reward
        steps += 1
    assert steps == 20


def test_policies_from_python_and_a_trained_model(tmp_path):
    model = tmp_path / "model"
    subprocess.run([CLI, "train", "--algo", "dqn-replay", "--points", "6", "--episodes", "5",
                    "--seed", "3", "--quiet", "--out", str(model)], check=True,
                   capture_output=True)
    env = uavnav.UavRelayEnv(config={"scenario.num_points": 6}, seed=3)
    for spec in ("greedy", "greedy-shaped", "patrol", "random-safe", "planner", str(model)):
        policy = uavnav.make_policy(spec, env)
        _, info = env.reset()
        a = policy(env)
        assert info["action_mask"][a] == 1
    want = cli_json("evaluate", "--model", str(model), "--episodes", "2", "--seed", "3")
    got = uavnav.simulate(str(model), episodes=2, seed=3, config={"scenario.num_points": 6})
    assert got["metrics"] == want["metrics"]
    # Test-time search from Python plays `uavnav evaluate --search-candidates 3`'s episodes.
    want = cli_json("evaluate", "--model", str(model), "--episodes", "2", "--seed", "3",
                    "--search-candidates", "3")
    searching = uavnav.make_policy(str(model), env, search_candidates=3)
    assert searching.name == "dqn-replay+search3"
    rewards = []
    for k in range(2):
        env.reset(seed=3) if k == 0 else env.reset()
        done = False
        while not done:
            _, _, done, _, _ = env.step(searching(env))
        rewards.append(env.metrics()["cumulative_reward"])
    assert sum(rewards) / 2 == pytest.approx(want["metrics"]["cumulative_reward"]["mean"],
                                             abs=1e-9)
    with pytest.raises(ValueError, match="search_candidates = 2: test-time search is for a "
                                         "trained model"):
        uavnav.make_policy("greedy", env, search_candidates=2)
    with pytest.raises(ValueError, match="search_candidates = -1"):
        uavnav.make_policy(str(model), env, search_candidates=-1)


def test_no_reference_leaks_over_100k_steps():
    vec = uavnav.VectorEnv(8, config={"scenario.num_points": 6}, seed=1)
    obs, info = vec.reset()
    actions = np.zeros(8, dtype=np.int64)

    def run(steps):
        nonlocal info
        for _ in range(steps):
            obs, rew, term, trunc, info = vec.step(actions)

    single = uavnav.UavRelayEnv(config={"scenario.num_points": 6})
    single.reset()

    def run_single(steps):
        for _ in range(steps):
            _, _, done, _, _ = single.step(0)
            if done:
                single.reset()

    run(2000)
    run_single(2000)
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    run(6250)  # 8 envs x 6250 = 50k env steps
    run_single(50000)
    after = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    assert after - before < 2048, f"max RSS grew by {after - before} KiB over 10^5 steps"


def test_torch_example_runs_a_few_hundred_steps():
    pytest.importorskip("torch")
    example = pathlib.Path(__file__).resolve().parents[2] / "examples" / "torch_dqn.py"
    out = subprocess.run([sys.executable, str(example), "--points", "6",
                          "--envs", "8", "--steps", "400", "--test-episodes", "2"],
                         check=True, capture_output=True, text=True, env=dict(os.environ)).stdout
    assert "torch-dqn" in out and "greedy" in out


def test_numpy_reference_slot_equals_the_cpp_env():
    """bench/numpy_env.py, the NumPy side of the speed ratio, is the same model."""
    bench = pathlib.Path(__file__).resolve().parents[2] / "bench"
    sys.path.insert(0, str(bench))
    try:
        import numpy_env
    finally:
        sys.path.remove(str(bench))
    assert numpy_env.check(episodes=2, seed=4) <= 1e-9


def test_training_episode_reset_replays_the_trainers_demonstrations(tmp_path):
    """reset(options={"training_episode": e}) is episode e of `uavnav train --seed S`: the
    teacher's demonstrations replayed here give the trainer's own training.csv metrics."""
    model = tmp_path / "model"
    sets = ["scenario.horizon_slots=20", "agent_uavnav.demo_episodes=2",
            "agent_uavnav.demo_candidates=2"]
    subprocess.run([CLI, "train", "--algo", "uavnav", "--points", "8", "--episodes", "2",
                    "--seed", "2", "--quiet", "--out", str(model)]
                   + [a for kv in sets for a in ("--set", kv)], check=True, capture_output=True)
    with open(model / "training.csv") as f:
        rows = list(csv.DictReader(f))
    env = uavnav.UavRelayEnv(config=["scenario.num_points=8", "scenario.horizon_slots=20",
                                     "planner.candidates=2"], seed=2)
    teacher = uavnav.make_policy("planner", env)
    for e in range(2):
        env.reset(options={"training_episode": e})
        done = False
        while not done:
            _, _, done, _, _ = env.step(teacher(env))
        m = env.metrics()
        assert m["mean_aoi"] == pytest.approx(float(rows[e]["mean_aoi"]), abs=1e-8)
        assert m["mean_ee_normalised"] == pytest.approx(float(rows[e]["mean_ee"]), abs=1e-8)
    # The test episodes go on where they were.
    other = uavnav.UavRelayEnv(config=SMALL, seed=5)
    fresh = uavnav.UavRelayEnv(config=SMALL, seed=5)
    other.reset(seed=5)
    fresh.reset(seed=5)
    train_obs, _ = other.reset(options={"training_episode": 0})
    after, _ = other.reset()
    want, _ = fresh.reset()
    assert np.array_equal(after, want) and not np.array_equal(train_obs, want)
    for bad in ({"training_episode": -1}, {"training_episode": 1.5}, 1):
        with pytest.raises(ValueError):
            other.reset(options=bad)
    with pytest.warns(UserWarning, match=r"options \['episode'\] ignored"):
        other.reset(options={"episode": 0})
    with pytest.raises(ValueError):
        other.reset(seed=3, options={"training_episode": 0})


def test_planner_agreement_script_counts_the_planners_own_actions():
    """scripts/planner_agreement.py: a second planner agrees on every slot; greedy-shaped on
    fewer, and never more than its per-UAV moves."""
    script = pathlib.Path(__file__).resolve().parents[2] / "scripts" / "planner_agreement.py"
    out = subprocess.run([sys.executable, str(script), "--seed", "2", "--episodes", "2",
                          "--points", "8", "--set", "scenario.horizon_slots=20",
                          "planner", "greedy-shaped"],
                         check=True, capture_output=True, text=True, env=dict(os.environ)).stdout
    rows = {line.split("|")[1].strip(): [float(x) for x in line.split("|")[2:4]]
            for line in out.splitlines() if line.startswith("| ") and "policy" not in line}
    assert "40 slots" in out
    assert rows["planner"] == [1.0, 1.0]
    joint, per_uav = rows["greedy-shaped"]
    assert 0.0 < joint < 1.0 and joint <= per_uav <= 1.0
    bad = subprocess.run([sys.executable, str(script), "--episodes", "0", "greedy"],
                         capture_output=True, text=True, env=dict(os.environ))
    assert bad.returncode == 2 and "--episodes = 0" in bad.stderr


def test_imitation_probe_script_runs_when_torch_is_there():
    """scripts/imitation_probe.py (optional: needs torch) on a tiny case; a bad count exits 2."""
    pytest.importorskip("torch")
    script = pathlib.Path(__file__).resolve().parents[2] / "scripts" / "imitation_probe.py"
    out = subprocess.run([sys.executable, str(script), "--seed", "2", "--points", "8",
                          "--train-episodes", "2", "--test-episodes", "1", "--epochs", "3",
                          "--hidden", "16", "--candidates", "2", "--layout",
                          "--set", "scenario.horizon_slots=20"],
                         check=True, capture_output=True, text=True, env=dict(os.environ)).stdout
    assert "40 training slots, 20 test slots" in out and "accuracy" in out
    bad = subprocess.run([sys.executable, str(script), "--epochs", "0"],
                         capture_output=True, text=True, env=dict(os.environ))
    assert bad.returncode == 2 and "--epochs = 0" in bad.stderr


def test_agents_table_search_rows_pair_each_search_with_the_planner_of_its_budget(tmp_path):
    """scripts/agents_table.py --search: AGENT+search1 is the agent itself and planner-c1 is
    greedy-shaped (one candidate plays the rollout policy); every row keeps its wall time, and
    --from-json prints the same paired rows."""
    script = pathlib.Path(__file__).resolve().parents[2] / "scripts" / "agents_table.py"
    tiny = ["--set", "scenario.horizon_slots=20", "--set", "agent_uavnav.train_episodes=4",
            "--set", "agent_uavnav.demo_episodes=1", "--set", "agent_uavnav.learn_start_steps=20"]
    subprocess.run([sys.executable, str(script), "--uavnav", CLI, "--points", "6", "--seeds",
                    "11", "12", "--episodes", "3", "--agents", "uavnav", "--baselines",
                    "greedy-shaped", "--search", "1", "2", "--out", str(tmp_path)] + tiny,
                   check=True, capture_output=True, text=True)
    data = json.loads((tmp_path / "agents.json").read_text())
    rows = {(r["seed"], r["policy"]): r for r in data["rows"]}
    for seed in (11, 12):
        assert rows[(seed, "uavnav+search1")]["metrics"] == rows[(seed, "uavnav")]["metrics"]
        assert rows[(seed, "planner-c1")]["metrics"] == rows[(seed, "greedy-shaped")]["metrics"]
        assert (seed, "planner-c2") in rows
    # Two candidates never score below the agent alone, and the search did run.
    gains = [rows[(s, "uavnav+search2")]["metrics"]["cumulative_reward"]["mean"] -
             rows[(s, "uavnav")]["metrics"]["cumulative_reward"]["mean"] for s in (11, 12)]
    assert min(gains) >= -1e-9 and max(gains) > 0
    assert all(r["wall_s"] >= 0 for r in data["rows"])
    out = subprocess.run([sys.executable, str(script), "--from-json", str(tmp_path / "agents.json"),
                          "--agents", "uavnav", "--baselines", "greedy-shaped", "--search", "1",
                          "2"], check=True, capture_output=True, text=True).stdout
    assert "| uavnav+search2 | planner-c2 |" in out and "Test wall time per seed" in out


def test_search_frontier_draws_both_searches_and_refuses_rows_without_times(tmp_path):
    """scripts/search_frontier.py (matplotlib): a PNG from agents_table.py --search rows; rows
    without wall times, or one searcher with a single K, exit 2 and write nothing."""
    pytest.importorskip("matplotlib")
    plot = pathlib.Path(__file__).resolve().parents[2] / "scripts" / "search_frontier.py"

    def row(seed, policy, reward, wall):
        return {"seed": seed, "policy": policy, "wall_s": wall,
                "metrics": {"cumulative_reward": {"mean": reward + seed}}}

    table = (("uavnav", 10, 0.1), ("uavnav+search2", 14, 2), ("planner-c2", 12, 1),
             ("planner", 15, 10), ("greedy-shaped", 9, 0.1))
    rows = [row(s, p, r, w) for s in (1, 2) for p, r, w in table]
    (tmp_path / "a.json").write_text(json.dumps({"points": 14, "rows": rows}))
    png = tmp_path / "f.png"
    subprocess.run([sys.executable, str(plot), str(tmp_path / "a.json"), "--out", str(png)],
                   check=True, capture_output=True, text=True)
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    for r in rows:
        del r["wall_s"]
    (tmp_path / "b.json").write_text(json.dumps({"points": 14, "rows": rows}))
    bad = subprocess.run([sys.executable, str(plot), str(tmp_path / "b.json"), "--out",
                          str(tmp_path / "x.png")], capture_output=True, text=True)
    assert bad.returncode == 2 and "no wall_s" in bad.stderr
    one_k = [row(s, p, r, w) for s in (1, 2) for p, r, w in table if p != "planner"]
    (tmp_path / "c.json").write_text(json.dumps({"points": 14, "rows": one_k}))
    bad = subprocess.run([sys.executable, str(plot), str(tmp_path / "c.json"), "--out",
                          str(tmp_path / "x.png")], capture_output=True, text=True)
    assert bad.returncode == 2 and "at least two K" in bad.stderr
    assert not (tmp_path / "x.png").exists()
