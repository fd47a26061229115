"""PettingZoo's own API tests on the multi-agent view (docs/python.md, "Multi-agent view").
PettingZoo is not in Debian 12: the test command puts the unmodified copy of
../shared/vendor/python on PYTHONPATH where that folder exists; elsewhere these tests skip."""
import numpy as np
import pytest

import uavnav

pettingzoo = pytest.importorskip(
    "pettingzoo", reason="PettingZoo is not importable (pip install pettingzoo, or put "
    "../shared/vendor/python on PYTHONPATH); the conformance tests are skipped")
from pettingzoo.test import api_test, parallel_api_test, parallel_seed_test  # noqa: E402
from pettingzoo.utils.conversions import parallel_to_aec  # noqa: E402

SMALL = {"scenario.num_points": 8, "scenario.horizon_slots": 30}
# PettingZoo's tests reset with options={"options": 1}: uavnav ignores unknown keys, warning.
IGNORED_OPTION = "ignore:options \\['options'\\] ignored by reset:UserWarning"


@pytest.mark.filterwarnings(IGNORED_OPTION)
@pytest.mark.parametrize("seed", [1, 2, 3])
def test_parallel_api_test_passes(seed):
    env = uavnav.ParallelUavRelayEnv(config=SMALL, seed=seed)
    assert isinstance(env, pettingzoo.ParallelEnv)
    parallel_api_test(env, num_cycles=200)


def test_parallel_seed_test_passes():
    parallel_seed_test(lambda: uavnav.ParallelUavRelayEnv(config=SMALL, seed=4))


@pytest.mark.filterwarnings(IGNORED_OPTION)
def test_parallel_to_aec_passes_api_test():
    api_test(parallel_to_aec(uavnav.ParallelUavRelayEnv(config=SMALL, seed=5)),
             num_cycles=200)


def test_spaces_state_and_counts():
    env = uavnav.ParallelUavRelayEnv(config=SMALL, seed=1)
    assert env.max_num_agents == 3 and env.num_agents == 0
    obs, infos = env.reset(seed=1)
    assert env.num_agents == 3
    assert set(env.observation_spaces) == set(env.action_spaces) == set(env.possible_agents)
    assert env.action_space("uav_0") is env.action_spaces["uav_0"]
    assert np.array_equal(env.state(), obs["uav_0"]) and env.state() in env.state_space
    for agent in env.agents:
        assert infos[agent]["action_mask"].dtype == np.int8
        assert infos[agent]["action_mask"][0] == 1  # staying is always a move


def test_an_agents_invalid_move_is_stay_or_a_named_error():
    env = uavnav.ParallelUavRelayEnv(config=SMALL, seed=1)
    strict = uavnav.ParallelUavRelayEnv(config=SMALL, seed=1, invalid_action="raise")
    _, infos = env.reset(seed=1)
    strict.reset(seed=1)
    mask = infos["uav_1"]["action_mask"]
    bad = int(np.flatnonzero(mask == 0)[0])
    actions = {"uav_0": 0, "uav_1": bad, "uav_2": 0}
    with pytest.raises(ValueError, match=rf"actions\['uav_1'\] = {bad}: not a valid move"):
        strict.step(actions)
    _, _, _, _, infos = env.step(actions)
    assert infos["uav_1"]["invalid_move"] and not infos["uav_0"]["invalid_move"]
    assert infos["uav_1"]["played_action"] == 0  # everyone stayed
    with pytest.raises(ValueError, match=r"actions\['uav_0'\] = 1.5"):
        env.step({"uav_0": 1.5, "uav_1": 0, "uav_2": 0})
    with pytest.raises(ValueError, match="unknown agents"):
        env.step({"uav_0": 0, "uav_1": 0, "uav_2": 0, "uav_9": 0})
