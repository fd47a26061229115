"""The single environment (Gymnasium 1.x semantics) and the batched vector environment."""
import numpy as np

from . import _uavnav

try:
    import gymnasium as _gym

    _EnvBase = _gym.Env
    Discrete = _gym.spaces.Discrete
    Box = _gym.spaces.Box
except ImportError:  # The same duck-typed API without Gymnasium.
    _EnvBase = object

    class Discrete:
        """Like gymnasium.spaces.Discrete: actions 0 .. n-1."""

        def __init__(self, n, seed=None):
            self.n = int(n)
            self.shape = ()
            self.dtype = np.dtype(np.int64)
            self.start = 0
            self._rng = np.random.default_rng(seed)

        def sample(self, mask=None):
            if mask is None:
                return int(self._rng.integers(self.n))
            choices = np.flatnonzero(np.asarray(mask))
            return int(self._rng.choice(choices)) if len(choices) else 0

        def contains(self, x):
            return isinstance(x, (int, np.integer)) and 0 <= int(x) < self.n

        def seed(self, seed=None):
            self._rng = np.random.default_rng(seed)

        def __repr__(self):
            return f"Discrete({self.n})"

    class Box:
        """Like gymnasium.spaces.Box: a box [low, high]^shape of `dtype`."""

        def __init__(self, low, high, shape, dtype=np.float32, seed=None):
            self.shape = tuple(shape)
            self.dtype = np.dtype(dtype)
            self.low = np.full(self.shape, low, dtype=self.dtype)
            self.high = np.full(self.shape, high, dtype=self.dtype)
            self._rng = np.random.default_rng(seed)

        def sample(self):
            return self._rng.uniform(self.low, self.high).astype(self.dtype)

        def contains(self, x):
            x = np.asarray(x)
            return x.shape == self.shape and bool(np.all(x >= self.low) and np.all(x <= self.high))

        def seed(self, seed=None):
            self._rng = np.random.default_rng(seed)

        def __repr__(self):
            return f"Box({self.low.min()}, {self.high.max()}, {self.shape}, {self.dtype})"


def _toml_value(value):
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return value
    return repr(value)


def config_args(config=None):
    """(path, overrides) for the C++ core from a config given as None (the defaults), a TOML
    file path, a dict ({"scenario.num_points": 10} or {"scenario": {"num_points": 10}}) or a
    list of --set style "section.key=value" strings."""
    if config is None:
        return "", []
    if isinstance(config, str):
        return config, []
    if isinstance(config, dict):
        overrides = []
        for key, value in config.items():
            if isinstance(value, dict):
                overrides += [f"{key}.{k}={_toml_value(v)}" for k, v in value.items()]
            else:
                overrides.append(f"{key}={_toml_value(value)}")
        return "", overrides
    if isinstance(config, (list, tuple)):
        return "", [str(item) for item in config]
    raise ValueError(f"config = {config!r}: expected None, a TOML path, a dict or a list of "
                     "'section.key=value' strings")


def _seed(name, value):
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 0:
        raise ValueError(f"{name} = {value!r}: expected a whole number >= 0")
    return int(value)


class UavRelayEnv(_EnvBase):
    """One UAV relay episode after another, Gymnasium-style (docs/python.md).

    The trajectory graph comes from `seed` (as `uavnav simulate --seed`); episode k after
    reset(seed=S) is episode k of `uavnav simulate --seed S` (index 0). reward is eq. (19);
    terminated is True at the horizon T or when every battery is empty (T is part of the
    problem: (16) is scored there); truncated is always False. info carries the slot's EE,
    AoI, the (15)-(18) flags, action_mask (valid joint actions) and safe_action_mask (the
    agents' set A_{s_t}).

    obs_mode: "env" (the environment's observation, mdp.observation = rich or paper) or
    "agent" (the DQN agents' features).
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 4}

    def __init__(self, config=None, seed=1, obs_mode="env", index=0, render_mode=None):
        path, overrides = config_args(config)
        self._core = _uavnav.Env(path, overrides, _seed("seed", seed), _seed("index", index),
                                 obs_mode)
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode = {render_mode!r}: allowed None, 'rgb_array'")
        self.render_mode = render_mode
        self.action_space = Discrete(self._core.num_actions)
        self.observation_space = Box(0.0, 1.0, (self._core.obs_size,), np.float32)
        self.num_uavs = self._core.num_uavs
        self.moves_per_uav = self._core.moves_per_uav
        self.horizon = self._core.horizon

    def reset(self, seed=None, options=None):
        """options={"training_episode": e}: training episode e of the run seed (the `seed` the
        env was made with), exactly as `uavnav train --seed` plays it, instead of the next test
        episode; a later reset() goes on with the test episodes."""
        if options:
            if set(options) != {"training_episode"} or seed is not None:
                raise ValueError(f"options = {options!r}, seed = {seed!r}: reset takes only "
                                 "options={'training_episode': e}, without a seed")
            e = options["training_episode"]
            if isinstance(e, bool) or not isinstance(e, int) or e < 0:
                raise ValueError(f"options['training_episode'] = {e!r}: an int >= 0 expected")
            return self._core.reset_to_training_episode(e), self._core.info()
        obs = self._core.reset(None if seed is None else _seed("seed", seed))
        return obs, self._core.info()

    def step(self, action):
        obs, reward, terminated, info = self._core.step(int(action))
        return obs, reward, terminated, False, info

    def action_masks(self):
        """The agents' action set A_{s_t} (1 = allowed), as sb3-contrib's MaskablePPO asks."""
        return self._core.mask("safe")

    def metrics(self):
        """The metrics of the slots played so far (names: uavnav.metric_names())."""
        return self._core.metrics()

    @property
    def episode_seed(self):
        return self._core.episode_seed

    def render(self):
        return render_rgb(self._core.layout())

    def close(self):
        pass


def render_rgb(layout, size=256):
    """An RGB array of the map: links grey, devices blue, points black, b gold, UAVs red."""
    img = np.full((size, size, 3), 255, dtype=np.uint8)
    scale = (size - 1) / layout["area_m"]

    def px(x, y):
        return (int(np.clip(size - 1 - y * scale, 0, size - 1)),
                int(np.clip(x * scale, 0, size - 1)))

    points = layout["points"]
    for a, b in layout["links"]:
        (r0, c0), (r1, c1) = px(*points[a]), px(*points[b])
        for t in np.linspace(0.0, 1.0, 64):
            img[int(r0 + t * (r1 - r0)), int(c0 + t * (c1 - c0))] = (190, 190, 190)
    for x, y in layout["devices"]:
        r, c = px(x, y)
        img[r, c] = (40, 90, 220)
    for k, (x, y) in enumerate(points):
        r, c = px(x, y)
        img[max(r - 2, 0):r + 3, max(c - 2, 0):c + 3] = (230, 180, 0) if k == 0 else (0, 0, 0)
    for p in layout["uav_points"]:
        r, c = px(*points[p])
        img[max(r - 4, 0):r + 5, max(c - 4, 0):c - 1] = (220, 30, 30)
    return img


class VectorEnv:
    """num_envs environments of one scenario, stepped in C++ from one call (EnvPool-style).

    Env i is UavRelayEnv(config, seed, index=i): its episodes come from (seed, i), so results
    do not depend on num_threads. step(actions) takes an int array of shape (num_envs,) and
    returns numpy arrays that the next reset() or step() overwrites in place (copy=True
    returns copies instead) (obs [N, O] float32, rewards [N] float64, terminated [N] bool,
    truncated [N] bool, info) with info["action_mask"] [N, A] uint8 (mask = "safe": the
    agents' set; "valid": every valid joint action). Autoreset follows Gymnasium's next-step
    mode: the step after an env's episode ends resets it (its action is ignored) and returns
    the new episode's first observation with reward 0. The mask returned with an episode's
    last observation allows only action 0 (stay), since that action is ignored.
    """

    def __init__(self, num_envs, config=None, seed=1, num_threads=1, obs_mode="env",
                 mask="safe", copy=False):
        path, overrides = config_args(config)
        self.copy = bool(copy)
        self._core = _uavnav.VectorEnv(int(num_envs), path, overrides, _seed("seed", seed),
                                       int(num_threads), obs_mode, mask)
        self.num_envs = self._core.num_envs
        # Joint action = sum over UAVs u of move_u * moves_per_uav**u (as UavRelayEnv).
        self.num_uavs = self._core.num_uavs
        self.moves_per_uav = self._core.moves_per_uav
        self.single_action_space = Discrete(self._core.num_actions)
        self.single_observation_space = Box(0.0, 1.0, (self._core.obs_size,), np.float32)
        self.observation_space = Box(0.0, 1.0, (self.num_envs, self._core.obs_size), np.float32)

    def reset(self, seed=None, options=None):
        if options:
            raise ValueError(f"options = {options!r}: reset takes no options")
        obs, masks = self._core.reset(None if seed is None else _seed("seed", seed))
        if self.copy:
            obs, masks = obs.copy(), masks.copy()
        return obs, {"action_mask": masks}

    def step(self, actions):
        out = self._core.step(np.asarray(actions))
        if self.copy:
            out = tuple(a.copy() for a in out)
        obs, rewards, terminated, truncated, masks = out
        return obs, rewards, terminated, truncated, {"action_mask": masks}

    def metrics(self, index):
        """Env `index`'s metrics of its current episode so far."""
        return self._core.metrics(int(index))

    def close(self):
        pass
