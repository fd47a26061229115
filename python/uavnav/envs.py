"""The single environment (Gymnasium 1.x semantics)."""
import warnings

import numpy as np

from . import _uavnav
from ._compat import Box, Discrete, EnvBase

_UINT64_LIMIT = 2**64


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
                if not isinstance(key, str) or "." in key or not value:
                    raise ValueError(f"config[{key!r}] = {value!r}: a dict value is a section's "
                                     "keys ({'scenario': {'num_points': 10}}), so its key must be "
                                     "a section name and the dict not empty")
                overrides += [f"{key}.{k}={_toml_value(v)}" for k, v in value.items()]
            else:
                overrides.append(f"{key}={_toml_value(value)}")
        return "", overrides
    if isinstance(config, (list, tuple)):
        return "", [str(item) for item in config]
    raise ValueError(f"config = {config!r}: expected None, a TOML path, a dict or a list of "
                     "'section.key=value' strings")


def whole_number(name, value, low=0, high=_UINT64_LIMIT - 1):
    """`value` as an int in [low, high]; ValueError naming `name` for a bool, a float (even an
    integral one), a complex or an out-of-range number: nothing is truncated or wrapped."""
    if type(value) is int and low <= value <= high:  # the common case, first
        return value
    if isinstance(value, np.ndarray) and value.ndim == 0:
        value = value[()]
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
        raise ValueError(f"{name} = {value!r}: expected a whole number (int or numpy integer) "
                         f"in {low}..{high}")
    if not low <= int(value) <= high:
        raise ValueError(f"{name} = {value!r}: allowed {low}..{high}")
    return int(value)


def _seed(name, value):
    return whole_number(name, value)


def invalid_action_rule(value):
    """True for strict ('raise'), False for 'stay' (docs/python.md, "Invalid actions")."""
    if value not in ("stay", "raise"):
        raise ValueError(f"invalid_action = {value!r}: allowed 'stay' (an invalid move of a UAV "
                         "becomes stay, flagged in info) and 'raise' (ValueError)")
    return value == "raise"


def reset_options(options, known):
    """`options` as a dict; keys outside `known` are ignored with a warning that names them
    (Gymnasium and PettingZoo pass options through to every env)."""
    if options is None:
        return {}
    if not isinstance(options, dict):
        raise ValueError(f"options = {options!r}: expected a dict or None")
    unknown = sorted(str(k) for k in options if k not in known)
    if unknown:
        warnings.warn(f"options {unknown} ignored by reset (uavnav reads "
                      f"{sorted(known) or 'none'})", stacklevel=3)
    return {k: v for k, v in options.items() if k in known}


class UavRelayEnv(EnvBase):
    """One UAV relay episode after another, Gymnasium-style (docs/python.md).

    The trajectory graph comes from `seed` (as `uavnav simulate --seed`); episode k after
    reset(seed=S) is episode k of `uavnav simulate --seed S` (index 0). reward is eq. (19);
    terminated is True at the horizon T or when every battery is empty (T is part of the
    problem: (16) is scored there); truncated is always False. info carries the slot's EE,
    AoI, the (15)-(18) flags, action_mask (valid joint actions, int8) and safe_action_mask (the
    agents' set A_{s_t}).

    obs_mode: "env" (the environment's observation, mdp.observation = rich or paper) or
    "agent" (the DQN agents' features). mask: what info["action_mask"] marks, "valid" (every
    valid joint action) or "safe" (A_{s_t}, as VectorEnv's default). invalid_action: "stay" (default: a UAV whose move does
    not exist now stays; info["invalid_action"] flags it and info["played_action"] is the joint
    action played) or "raise" (ValueError).
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 4}

    def __init__(self, config=None, seed=1, obs_mode="env", index=0, render_mode=None,
                 invalid_action="stay", mask="valid"):
        path, overrides = config_args(config)
        self._strict = invalid_action_rule(invalid_action)
        if mask not in ("valid", "safe"):
            raise ValueError(f"mask = {mask!r}: allowed 'valid' (info['action_mask'] marks every "
                             "valid joint action) and 'safe' (the agents' set A_{s_t})")
        self._safe_mask = mask == "safe"
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode = {render_mode!r}: allowed None, 'rgb_array'")
        # The index shifts the episode stream by index * 2^32 (docs/python.md): keep it below
        # 2^32 so that no two indices share a stream.
        self._core = _uavnav.Env(path, overrides, _seed("seed", seed),
                                 whole_number("index", index, 0, 2**32 - 1), obs_mode)
        self.render_mode = render_mode
        self.invalid_action = invalid_action
        self.action_space = Discrete(self._core.num_actions)
        self.observation_space = Box(0.0, 1.0, (self._core.obs_size,), np.float32)
        self.num_uavs = self._core.num_uavs
        self.moves_per_uav = self._core.moves_per_uav
        self.horizon = self._core.horizon

    def reset(self, seed=None, options=None):
        """options={"training_episode": e}: training episode e of the run seed (the `seed` the
        env was made with), exactly as `uavnav train --seed` plays it, instead of the next test
        episode; a later reset() goes on with the test episodes. Other option keys are ignored
        with a warning. seed also seeds np_random (Gymnasium's), which uavnav itself never
        uses."""
        options = reset_options(options, {"training_episode"})
        if seed is not None:
            seed = _seed("seed", seed)
        super().reset(seed=seed)
        if "training_episode" in options:
            if seed is not None:
                raise ValueError(f"options = {options!r}, seed = {seed!r}: a training episode "
                                 "comes from the env's own run seed; give no seed with it")
            e = whole_number("options['training_episode']", options["training_episode"])
            return self._core.reset_to_training_episode(e), self._info(self._core.info())
        obs = self._core.reset(seed)
        return obs, self._info(self._core.info())

    def step(self, action):
        action = whole_number("action", action, 0, self.action_space.n - 1)
        obs, reward, terminated, info = self._core.step(action, self._strict)
        if self._safe_mask:
            info["action_mask"] = info["safe_action_mask"]
        return obs, reward, terminated, False, info

    def _info(self, info):
        if self._safe_mask:
            info["action_mask"] = info["safe_action_mask"]
        return info

    def __copy__(self):
        raise TypeError("UavRelayEnv cannot be copied: the copy would share the C++ state; "
                        "make another UavRelayEnv with the same config and seed")

    def __deepcopy__(self, memo):
        raise TypeError("UavRelayEnv cannot be deep-copied: make another UavRelayEnv with the "
                        "same config and seed, and reset it to the same episode")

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
        """The map as an RGB array (also without render_mode="rgb_array", as before)."""
        return render_rgb(self._core.layout())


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
