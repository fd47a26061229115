"""Gymnasium's own checkers, vector envs and wrappers on uavnav (docs/python.md, "Gymnasium
and PettingZoo"). The packages are not in Debian 12: the test command puts the unmodified
copies of ../shared/vendor/python on PYTHONPATH where that folder exists; elsewhere these tests
skip with a message."""
import warnings

import numpy as np
import pytest

import uavnav

gym = pytest.importorskip(
    "gymnasium", reason="Gymnasium is not importable (pip install gymnasium, or put "
    "../shared/vendor/python on PYTHONPATH); the conformance tests are skipped")
from gymnasium.utils.env_checker import check_env  # noqa: E402
from gymnasium.wrappers import PassiveEnvChecker  # noqa: E402

SMALL = {"scenario.num_points": 8}
SHORT = {"scenario.num_points": 6, "scenario.horizon_slots": 4}


def quiet_check_env(env):
    """check_env, failing on any warning but the one about testing other render modes, which
    needs a spec (the gym.make case below covers it)."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_env(env)
    other = [str(w.message) for w in caught if "alternative render modes" not in str(w.message)]
    assert other == []


@pytest.mark.parametrize("render_mode", [None, "rgb_array"])
def test_check_env_passes_on_every_seed(render_mode):
    for seed in range(12):  # check_env samples unmasked actions: every seed must pass
        quiet_check_env(uavnav.UavRelayEnv(config=SMALL, seed=seed, render_mode=render_mode))


def test_check_env_through_gym_make_covers_the_render_modes():
    env = gym.make("uavnav/UavRelay-v0", config=SMALL, seed=2)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_env(env.unwrapped)
    assert [str(w.message) for w in caught] == []
    assert env.unwrapped.spec.id == "uavnav/UavRelay-v0"


@pytest.mark.parametrize("masked", [True, False])
def test_passive_env_checker_over_whole_episodes(masked):
    for seed in range(6):
        env = PassiveEnvChecker(uavnav.UavRelayEnv(config=SMALL, seed=seed))
        env.action_space.seed(seed)
        obs, info = env.reset(seed=seed)
        terminated = False
        while not terminated:
            mask = info["action_mask"] if masked else None
            action = env.action_space.sample(mask=mask)
            obs, reward, terminated, truncated, info = env.step(action)
            assert info["invalid_action"] == (not masked and info["played_action"] != action)
            assert obs in env.observation_space and not truncated


def test_np_random_is_seeded_by_reset_without_changing_uavnavs_episodes():
    env = uavnav.UavRelayEnv(config=SMALL, seed=4)
    obs, _ = env.reset(seed=9)
    state = env.np_random.bit_generator.state
    again, _ = env.reset(seed=9)
    assert env.np_random.bit_generator.state == state and np.array_equal(obs, again)
    # uavnav's own stream is unchanged by the Gymnasium seeding: episode 0 of seed 9.
    plain = uavnav.UavRelayEnv(config=SMALL, seed=4)
    assert np.array_equal(plain.reset(seed=9)[0], obs)


def test_unmasked_sampling_plays_stay_for_each_invalid_move():
    """The invalid-action rule: each UAV whose move does not exist stays, the others move."""
    rng = np.random.default_rng(0)
    env = uavnav.UavRelayEnv(config=SMALL, seed=3)
    twin = uavnav.UavRelayEnv(config=SMALL, seed=3)
    strict = uavnav.UavRelayEnv(config=SMALL, seed=3, invalid_action="raise")
    _, info = env.reset(seed=3)
    twin.reset(seed=3)
    strict.reset(seed=3)
    invalid_seen = 0
    terminated = False
    while not terminated:
        action = int(rng.integers(env.action_space.n))
        moves_now = env.unwrapped._core.uav_moves()
        moves = [(action // env.moves_per_uav ** u) % env.moves_per_uav
                 for u in range(env.num_uavs)]
        expected = sum((m if m < n else 0) * env.moves_per_uav ** u
                       for u, (m, n) in enumerate(zip(moves, moves_now)))
        if info["action_mask"][action] == 0:
            with pytest.raises(ValueError, match="invalid_action = 'raise'"):
                strict.step(action)
        obs, reward, terminated, _, info = env.step(action)
        assert info["played_action"] == expected
        assert info["invalid_moves"] == sum(m >= n for m, n in zip(moves, moves_now))
        assert info["invalid_action"] == (info["invalid_moves"] > 0)
        invalid_seen += info["invalid_moves"]
        obs2, reward2, _, _, _ = twin.step(expected)
        strict.step(expected)
        assert np.array_equal(obs, obs2) and reward == reward2
    assert invalid_seen > 0


def test_info_values_batch_into_int64_or_their_own_dtype():
    env = uavnav.UavRelayEnv(config=SMALL, seed=1)
    _, info = env.reset(seed=1)
    assert isinstance(info["episode_seed"], np.uint64)
    _, _, _, _, info = env.step(0)
    for key, value in info.items():
        if isinstance(value, int) and not isinstance(value, bool):
            assert -2**63 <= value < 2**63, key


def test_non_integral_actions_and_seeds_are_refused():
    env = uavnav.UavRelayEnv(config=SMALL, seed=1)
    env.reset()
    for bad in (1.99, 1.0, True, 1 + 0j, "1", 2**40, -1):
        with pytest.raises(ValueError, match="action"):
            env.step(bad)
    for bad in (1.9, True, -1, 2**64):
        with pytest.raises(ValueError, match="seed"):
            env.reset(seed=bad)
    with pytest.raises(ValueError, match="index"):
        uavnav.UavRelayEnv(config=SMALL, index=2**32)
    vec = uavnav.VectorEnv(2, config=SMALL)
    vec.reset()
    with pytest.raises(ValueError, match="actions: dtype float64"):
        vec.step([1.7, 2.7])
    with pytest.raises(ValueError, match="actions: dtype complex"):
        vec.step(np.array([1, 2], dtype=complex))


# -- Vector environments -----------------------------------------------------------------

def sub_env(i, seed=5, config=SHORT):
    return lambda: uavnav.UavRelayEnv(config=config, seed=seed, index=i)


def play_both(sync, ours, steps, seed):
    """Steps Gymnasium's vector env and uavnav.VectorEnv with the same actions (masked, and
    every other step unmasked) and checks that every array and every info key they share are
    equal, autoresets and invalid moves included."""
    rng = np.random.default_rng(seed)
    o1, i1 = sync.reset(seed=[seed] * sync.num_envs)
    o2, i2 = ours.reset(seed=seed)
    assert np.array_equal(o1, o2)
    assert np.array_equal(i1["episode_seed"], i2["episode_seed"])
    resets = 0
    for step in range(steps):
        masks = i2["action_mask"]
        actions = np.array([rng.choice(np.flatnonzero(m)) for m in masks], dtype=np.int64)
        if step % 2:  # unmasked: the vector env's invalid-move rule must be the single env's
            actions = rng.integers(masks.shape[1], size=len(masks)).astype(np.int64)
        o1, r1, t1, u1, i1 = sync.step(actions)
        o2, r2, t2, u2, i2 = ours.step(actions)
        assert np.array_equal(o1, o2) and np.array_equal(r1, r2)
        assert np.array_equal(t1, t2) and np.array_equal(u1, u2)
        shared = [k for k in i1 if k in i2 and not k.endswith("action_mask")]
        assert {k for k in i1 if not k.endswith("action_mask")} <= set(i2)
        for key in shared:
            assert np.array_equal(i1[key], i2[key]), key
        live = ~t1 & i2["_action_mask"]
        resets += int(np.sum(i1["slot"] == 0))
        assert np.array_equal(i1["action_mask"][live], i2["action_mask"][live])
    assert resets > 0  # the comparison crossed autoresets


def test_sync_vector_env_gives_exactly_uavnavs_vector_env():
    n = 4
    sync = gym.vector.SyncVectorEnv([sub_env(i) for i in range(n)])
    ours = uavnav.VectorEnv(n, config=SHORT, seed=5, mask="valid", copy=True)
    play_both(sync, ours, steps=14, seed=5)


def test_async_vector_env_and_make_vec_run():
    n = 3
    envs = gym.vector.AsyncVectorEnv([sub_env(i) for i in range(n)])
    try:
        ours = uavnav.VectorEnv(n, config=SHORT, seed=5, mask="valid", copy=True)
        play_both(envs, ours, steps=9, seed=5)
    finally:
        envs.close()
    for mode in ("sync", "async"):
        vec = gym.make_vec("uavnav/UavRelay-v0", num_envs=2, vectorization_mode=mode,
                           config=SHORT)
        obs, info = vec.reset(seed=1)
        vec.action_space.seed(1)
        for _ in range(6):  # unmasked samples: invalid moves become stay
            obs, _, _, _, info = vec.step(vec.action_space.sample())
        assert obs.shape == (2, vec.single_observation_space.shape[0])
        vec.close()
    vec = gym.make_vec("uavnav/UavRelay-v0", num_envs=3, config=SHORT)
    assert isinstance(vec.unwrapped, uavnav.VectorEnv) and vec.unwrapped.copy
    obs, _ = vec.reset(seed=2)
    nxt, *_ = vec.step(np.zeros(3, dtype=np.int64))
    assert nxt is not obs  # copies: a replay buffer may keep both


def test_uavnav_vector_env_is_a_gymnasium_vector_env():
    vec = uavnav.VectorEnv(3, config=SHORT, seed=2)
    assert isinstance(vec, gym.vector.VectorEnv)
    assert vec.metadata["autoreset_mode"] == gym.vector.AutoresetMode.NEXT_STEP
    assert isinstance(vec.action_space, gym.spaces.MultiDiscrete)
    assert list(vec.action_space.nvec) == [125] * 3
    assert vec.observation_space.shape == (3, vec.single_observation_space.shape[0])
    assert vec.unwrapped is vec and vec.spec is None and vec.render_mode is None
    assert not vec.closed
    obs, info = vec.reset(seed=[7, 8, 9])
    assert isinstance(vec.np_random, np.random.Generator)
    for i, s in enumerate([7, 8, 9]):
        single = uavnav.UavRelayEnv(config=SHORT, seed=2, index=i)
        assert np.array_equal(single.reset(seed=s)[0], obs[i])
    assert vec.get_attr("num_uavs") == (3, 3, 3)
    assert vec.get_attr("episode_seed") == tuple(info["episode_seed"])
    assert len(vec.call("metrics")) == 3
    vec.set_attr("tag", ["a", "b", "c"])
    assert vec.get_attr("tag") == ("a", "b", "c")
    with pytest.raises(AttributeError, match="num_uavs"):
        vec.set_attr("num_uavs", 4)
    with pytest.raises(AttributeError, match="no_such"):
        vec.get_attr("no_such")
    with pytest.raises(ValueError, match="seed: a list of 2 seeds for 3 envs"):
        vec.reset(seed=[1, 2])
    with pytest.raises(ValueError, match=r"seed\[1\]"):
        vec.reset(seed=[1, -2, 3])
    with pytest.warns(UserWarning, match="ignored"):
        vec.reset(options={"foo": 1})
    vec.close()
    assert vec.closed


def test_partial_reset_resets_only_the_masked_envs():
    vec = uavnav.VectorEnv(3, config=SHORT, seed=2, copy=True)
    obs0, _ = vec.reset(seed=2)
    obs1, *_ = vec.step(np.zeros(3, dtype=np.int64))
    obs, info = vec.reset(options={"reset_mask": np.array([False, True, False])})
    assert np.array_equal(obs[0], obs1[0]) and np.array_equal(obs[2], obs1[2])
    assert list(info["_slot"]) == [False, True, False] and info["slot"][1] == 0
    with pytest.raises(ValueError, match="reset_mask"):
        vec.reset(options={"reset_mask": [1, 0, 1]})


def test_gymnasium_vector_wrappers_run_on_uavnavs_vector_env():
    from gymnasium.wrappers.vector import (NormalizeObservation, NormalizeReward,
                                           RecordEpisodeStatistics)

    vec = RecordEpisodeStatistics(NormalizeReward(NormalizeObservation(
        uavnav.VectorEnv(4, config=SHORT, seed=3))))
    obs, info = vec.reset(seed=3)
    episodes = 0
    rng = np.random.default_rng(3)
    for _ in range(12):
        actions = np.array([rng.choice(np.flatnonzero(m)) for m in info["action_mask"]])
        obs, rewards, terminated, truncated, info = vec.step(actions)
        assert np.all(np.isfinite(obs)) and np.all(np.isfinite(rewards))
        if "episode" in info:
            episodes += int(info["_episode"].sum())
            assert np.all(info["episode"]["l"][info["_episode"]] == 4)
    assert episodes >= 8


def test_record_episode_statistics_returns_the_episode_reward():
    from gymnasium.wrappers.vector import RecordEpisodeStatistics

    vec = RecordEpisodeStatistics(uavnav.VectorEnv(2, config=SHORT, seed=4, copy=True))
    _, info = vec.reset(seed=4)
    total = np.zeros(2)
    while True:
        _, rewards, terminated, _, info = vec.step(np.zeros(2, dtype=np.int64))
        total += rewards
        if terminated.all():
            break
    assert np.allclose(info["episode"]["r"], total)
    for i in range(2):
        assert vec.unwrapped.metrics(i)["cumulative_reward"] == pytest.approx(total[i])


# -- A client written against Gymnasium's API only ---------------------------------------

@pytest.mark.parametrize("mode", ["vector_entry_point", "sync"])
def test_cleanrl_style_dqn_runs_on_gymnasiums_api_alone(mode):
    """examples/cleanrl_dqn.py imports nothing of uavnav (gym.make_vec("uavnav:...") does) and
    trains for a few thousand steps, then plays its test episodes."""
    pytest.importorskip("torch")
    import os
    import pathlib
    import subprocess
    import sys

    example = pathlib.Path(__file__).resolve().parents[2] / "examples" / "cleanrl_dqn.py"
    source = example.read_text()
    assert "import uavnav" not in source and "from uavnav" not in source
    out = subprocess.run([sys.executable, str(example), "--steps", "3000", "--envs", "8",
                          "--points", "6", "--test-episodes", "2", "--vectorization", mode],
                         check=True, capture_output=True, text=True, env=dict(os.environ))
    result = [line for line in out.stdout.splitlines() if line.startswith("RESULT")]
    assert len(result) == 1 and "over 2 test episodes, 3000 training steps" in result[0]
    assert np.isfinite(float(result[0].split()[3]))
    assert int(result[0].split()[-3]) > 100  # it learned: gradient steps were taken
