"""uavnav from Python: the UAV relay environment, batched stepping, the baselines, the planner
and trained models (docs/python.md). The C++ core does the work; this package gives it
Gymnasium's names.

    import uavnav
    env = uavnav.UavRelayEnv(config={"scenario.num_points": 10}, seed=1)
    obs, info = env.reset()
    greedy = uavnav.make_policy("greedy", env)
    obs, reward, terminated, truncated, info = env.step(greedy(env))
"""
from ._uavnav import ConfigError, InputError, metric_names  # noqa: F401
from ._compat import Box, Discrete, MultiDiscrete  # noqa: F401
from .envs import UavRelayEnv, config_args  # noqa: F401
from .multi_agent import ParallelUavRelayEnv  # noqa: F401
from .policies import Policy, make_policy, simulate  # noqa: F401
from .vector import VectorEnv  # noqa: F401

__all__ = ["UavRelayEnv", "VectorEnv", "ParallelUavRelayEnv", "make_policy", "Policy",
           "simulate", "Discrete", "Box", "MultiDiscrete", "ConfigError", "InputError", "metric_names",
           "config_args"]

try:  # Registered only where Gymnasium exists (it is not in Debian 12).
    import gymnasium as _gymnasium

    _gymnasium.register(id="uavnav/UavRelay-v0", entry_point="uavnav.envs:UavRelayEnv",
                        vector_entry_point="uavnav.vector:make_vector_env")
except ImportError:
    pass
