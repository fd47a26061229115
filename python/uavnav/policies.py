"""The baselines, the planner, the oracle and trained models as callables; simulate()."""
import math

from . import _uavnav
from .envs import UavRelayEnv, config_args

# Two-sided 95% Student t quantiles, dof 1..30 (then the normal one), as uavnav's stats.
_T95 = [12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179,
        2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064,
        2.060, 2.056, 2.052, 2.048, 2.045, 2.042]


class Policy:
    """A policy of uavnav: policy(env) returns its joint action for the current state of a
    UavRelayEnv. spec: greedy, greedy-shaped, greedy-credit, patrol, random-safe, random, stay,
    planner, oracle, or a model directory written by `uavnav train`. Bound to one env at a time (a
    model must fit the env's scenario and graph); called with another env it rebinds.
    search_candidates > 0 (a model only): the model searches at test time, as `uavnav evaluate
    --search-candidates K` (docs/planner.md, "The agent as the rollout policy")."""

    def __init__(self, spec, env=None, search_candidates=0):
        self.spec = str(spec)
        self.name = self.spec
        self.search_candidates = int(search_candidates)
        self._env_core = None
        self._core = None
        if env is not None:
            self._bind(env)

    def _bind(self, env):
        if not isinstance(env, UavRelayEnv):
            raise ValueError("env: expected a uavnav.UavRelayEnv")
        self._core = _uavnav.Policy(self.spec, env._core, self.search_candidates)
        self._env_core = env._core
        self.name = self._core.name

    def __call__(self, env):
        if self._core is None or env._core is not self._env_core:
            self._bind(env)
        return self._core.act(env._core)


def make_policy(spec, env, search_candidates=0):
    """uavnav's policy `spec` for `env` (checked now: a bad spec raises ValueError);
    search_candidates > 0: a model that searches at test time (Policy)."""
    return Policy(spec, env, search_candidates)


def _summary(values):
    n = len(values)
    mean = sum(values) / n
    if n < 2:
        return {"mean": mean, "ci95": 0.0, "n": n}
    sd = math.sqrt(sum((v - mean) ** 2 for v in values) / (n - 1))
    t = _T95[n - 2] if n - 1 <= 30 else 1.959964
    return {"mean": mean, "ci95": t * sd / math.sqrt(n), "n": n}


def simulate(policy, episodes=100, seed=1, config=None, gap=None, threads=1):
    """The metrics of `policy` over `episodes` test episodes of seed `seed`, as `uavnav
    simulate --json` prints them (a dict). policy: a spec string (run in C++, exactly the
    command's numbers; gap = "planner", "oracle" or "planner,oracle" adds the paired gaps;
    threads: C++ threads for the episodes, 0 = all cores, the same numbers for any count) or
    a callable f(env) -> action over a UavRelayEnv (metrics mean and 95% CI computed here
    from the same episodes)."""
    path, overrides = config_args(config)
    if isinstance(policy, str):
        refs = [] if gap in (None, "none") else [g for g in str(gap).split(",")]
        return _uavnav.simulate(policy, int(episodes), int(seed), path, overrides, refs,
                                int(threads))
    if gap not in (None, "none"):
        raise ValueError("gap: only for policies given by name (run in C++)")
    if threads != 1:
        raise ValueError("threads: only for policies given by name (run in C++)")
    env = UavRelayEnv(config=config, seed=seed)
    per_metric = {name: [] for name in _uavnav.metric_names()}
    for k in range(int(episodes)):
        env.reset(seed=seed) if k == 0 else env.reset()
        terminated = False
        while not terminated:
            _, _, terminated, _, _ = env.step(policy(env))
        for name, value in env.metrics().items():
            per_metric[name].append(value)
    return {"command": "simulate", "seed": int(seed), "episodes": int(episodes),
            "metrics": {name: _summary(v) for name, v in per_metric.items()}}
