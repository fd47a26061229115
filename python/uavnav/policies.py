"""The baselines, the planner, the oracle and trained models as callables; simulate()."""
from . import _uavnav
from .envs import UavRelayEnv, config_args, whole_number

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
        # The range is the core's (check_search_candidates); here only a whole number.
        self.search_candidates = whole_number("search_candidates", search_candidates, 0, 2**31 - 1)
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
    """Mean and 95% CI as the core computes them (one function for the project)."""
    mean, ci95, n = _uavnav.mean_ci95([float(v) for v in values])
    return {"mean": mean, "ci95": ci95, "n": n}


def simulate(policy, episodes=100, seed=1, config=None, gap=None, threads=1):
    """The metrics of `policy` over `episodes` test episodes of seed `seed`, as `uavnav
    simulate --json` prints them (a dict). policy: a spec string (run in C++, exactly the
    command's numbers; gap = "planner", "oracle" or "planner,oracle" adds the paired gaps;
    threads: C++ threads for the episodes, 0 = all cores, the same numbers for any count) or
    a callable f(env) -> action over a UavRelayEnv (metrics mean and 95% CI computed here
    from the same episodes)."""
    path, overrides = config_args(config)
    episodes = whole_number("episodes", episodes, 1, 2**31 - 1)
    seed = whole_number("seed", seed)
    threads = whole_number("threads", threads, 0, 4096)  # as the CLI's --threads
    if isinstance(policy, str):
        refs = [] if gap in (None, "none") else str(gap).split(",")
        if any(r not in ("planner", "oracle") for r in refs):
            raise ValueError(f"gap = {gap!r}: allowed None, 'none', 'planner', 'oracle', "
                             "'planner,oracle'")
        return _uavnav.simulate(policy, episodes, seed, path, overrides, refs, threads)
    if not callable(policy):
        raise ValueError(f"policy = {policy!r}: a spec string or a callable f(env) -> action")
    if gap not in (None, "none"):
        raise ValueError("gap: only for policies given by name (run in C++)")
    if threads != 1:
        raise ValueError("threads: only for policies given by name (run in C++)")
    env = UavRelayEnv(config=config, seed=seed)
    per_metric = {name: [] for name in _uavnav.metric_names()}
    for k in range(episodes):
        env.reset(seed=seed) if k == 0 else env.reset()
        terminated = False
        while not terminated:
            _, _, terminated, _, _ = env.step(policy(env))
        for name, value in env.metrics().items():
            per_metric[name].append(value)
    return {"command": "simulate", "seed": seed, "episodes": episodes,
            "metrics": {name: _summary(v) for name, v in per_metric.items()}}
