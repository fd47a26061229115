"""The batched environment: N environments stepped in C++ from one call (EnvPool-style), a
gymnasium.vector.VectorEnv where Gymnasium is importable (docs/python.md, "VectorEnv")."""
import numpy as np

from . import _uavnav
from ._compat import NEXT_STEP, Box, Discrete, MultiDiscrete, VectorEnvBase, batched_box, np_random
from .envs import config_args, invalid_action_rule, reset_options, whole_number

# The keys of a step's info that UavRelayEnv has only after a step (slot >= 1).
_STEP_KEYS = ("played_action", "invalid_action", "invalid_moves", "ee_bit_per_j",
              "normalised_ee", "mean_aoi", "uplink_bits", "delivered_bits", "energy_j",
              "trajectory_violated", "coverage_violated", "energy_violated", "aoi_violated")
_INT64_MAX = 2**63 - 1
_INT64 = np.dtype(np.int64)


class VectorEnv(VectorEnvBase):
    """num_envs environments of one scenario, stepped in C++ from one call.

    Env i is UavRelayEnv(config, seed, index=i): its episodes come from (seed, i), so results
    do not depend on num_threads. step(actions) takes an int array of shape (num_envs,) and
    returns numpy arrays that the next reset() or step() overwrites in place (copy=True
    returns copies instead): obs [N, O] float32, rewards [N] float64, terminated [N] bool,
    truncated [N] bool, and info in Gymnasium's vector format (each key an array over the
    envs, with its `_key` presence flags), with info["action_mask"] [N, A] int8 (mask =
    "safe": the agents' set; "valid": every valid joint action). Autoreset follows
    Gymnasium's next-step mode: the step after an env's episode ends resets it (its action is
    ignored) and returns the new episode's first observation with reward 0. The mask returned
    with an episode's last observation allows only action 0 (stay), since that action is
    ignored. invalid_action: as UavRelayEnv ("stay" or "raise").
    """

    metadata = {"autoreset_mode": NEXT_STEP, "render_modes": []}

    def __init__(self, num_envs, config=None, seed=1, num_threads=1, obs_mode="env",
                 mask="safe", copy=False, invalid_action="stay"):
        path, overrides = config_args(config)
        self.copy = bool(copy)
        self.invalid_action = invalid_action
        self._core = _uavnav.VectorEnv(
            whole_number("num_envs", num_envs, 1, 1_000_000), path, overrides,
            whole_number("seed", seed), whole_number("num_threads", num_threads, 1, 1024),
            obs_mode, mask, invalid_action_rule(invalid_action))
        self.num_envs = self._core.num_envs
        self.render_mode = None
        self.spec = None
        self.closed = False
        # Joint action = sum over UAVs u of move_u * moves_per_uav**u (as UavRelayEnv).
        self.num_uavs = self._core.num_uavs
        self.moves_per_uav = self._core.moves_per_uav
        self.single_action_space = Discrete(self._core.num_actions)
        self.single_observation_space = Box(0.0, 1.0, (self._core.obs_size,), np.float32)
        self.action_space = MultiDiscrete(np.full(self.num_envs, self._core.num_actions))
        self.observation_space = batched_box(self.single_observation_space, self.num_envs)
        self._info_arrays = self._core.info_arrays()
        self._templates = None  # the info dicts' contents, built at the first call
        self._user_attrs = {}

    # -- Gymnasium's VectorEnv API -------------------------------------------------------
    def reset(self, seed=None, options=None):
        """seed: None (every env's next episode), an int (the base seed of every env: env i
        plays episode 0 of (seed, i)) or a list of num_envs ints (env i's own base seed).
        options: {"reset_mask": bool array [N]} resets only the envs marked (Gymnasium's
        partial reset); other keys are ignored with a warning."""
        options = reset_options(options, {"reset_mask"})
        seeds = self._seeds(seed)
        if seeds:
            self._np_random, self._np_random_seed = np_random(seeds[0])
        reset_mask = None
        if "reset_mask" in options:
            reset_mask = np.asarray(options["reset_mask"])
            if reset_mask.dtype != np.bool_ or reset_mask.shape != (self.num_envs,):
                raise ValueError(f"options['reset_mask']: a bool array of shape "
                                 f"({self.num_envs},) expected, got {reset_mask.dtype} "
                                 f"{reset_mask.shape}")
        obs, masks = self._core.reset(seeds, reset_mask)
        info = self._info(masks, stepped=False)
        return (obs.copy(), info) if self.copy else (obs, info)

    def step(self, actions):
        if type(actions) is not np.ndarray or actions.dtype is not _INT64:
            actions = self._actions(actions)  # checked and converted; the core copies it
        obs, rewards, terminated, truncated, masks, all_stepped = self._core.step(actions)
        if all_stepped and not self.copy and self._templates is not None:  # the common case
            return obs, rewards, terminated, truncated, dict(self._templates[1])
        info = self._info(masks, stepped=True, all_stepped=all_stepped)
        if self.copy:
            obs, rewards = obs.copy(), rewards.copy()
            terminated, truncated = terminated.copy(), truncated.copy()
        return obs, rewards, terminated, truncated, info

    def render(self):
        return None

    def call(self, name, *args, **kwargs):
        """Per env: "metrics" (that env's metrics so far) or any attribute of get_attr."""
        if name == "metrics":
            return tuple(self._core.metrics(i) for i in range(self.num_envs))
        if name == "render":
            return tuple(None for _ in range(self.num_envs))
        return self.get_attr(name)

    def get_attr(self, name):
        """A tuple of num_envs values: the sub-environments' episode_seed, their shared
        attributes (spaces, num_uavs, moves_per_uav, metadata, ...) or one set with set_attr."""
        n = self.num_envs
        if name in self._user_attrs:
            return tuple(self._user_attrs[name])
        if name == "episode_seed":
            return tuple(np.uint64(self._core.episode_seed(i)) for i in range(n))
        if name == "action_space":
            return (self.single_action_space,) * n
        if name == "observation_space":
            return (self.single_observation_space,) * n
        if name in ("num_uavs", "moves_per_uav", "invalid_action", "render_mode", "spec",
                    "metadata"):
            return (getattr(self, name),) * n
        raise AttributeError(f"get_attr: {name!r} is not an attribute of uavnav's "
                             "sub-environments (episode_seed, action_space, observation_space, "
                             "num_uavs, moves_per_uav, invalid_action, render_mode, spec, "
                             "metadata, or one set with set_attr)")

    def set_attr(self, name, values):
        """Sets a user attribute on every env (a list of num_envs values, or one for all).
        The core's own attributes are fixed: make a new VectorEnv with another config."""
        if name in ("episode_seed", "action_space", "observation_space", "num_uavs",
                    "moves_per_uav", "invalid_action", "render_mode", "spec", "metadata"):
            raise AttributeError(f"set_attr: {name!r} is fixed by uavnav's C++ core; make a "
                                 "new VectorEnv with the config instead")
        if not isinstance(values, (list, tuple)):
            values = [values] * self.num_envs
        if len(values) != self.num_envs:
            raise ValueError(f"set_attr: {len(values)} values for {self.num_envs} envs")
        self._user_attrs[name] = list(values)

    # -- uavnav's own ----------------------------------------------------------------------
    def __copy__(self):
        raise TypeError("VectorEnv cannot be copied: the copy would share the C++ envs; make "
                        "another VectorEnv")

    def __deepcopy__(self, memo):
        raise TypeError("VectorEnv cannot be deep-copied: make another VectorEnv")

    @property
    def num_threads(self):
        """The threads stepping the envs (fewer than asked when the system refused some)."""
        return self._core.num_threads

    def metrics(self, index):
        """Env `index`'s metrics of its current episode so far."""
        return self._core.metrics(whole_number("index", index, 0, self.num_envs - 1))

    def _seeds(self, seed):
        if seed is None:
            return []
        if isinstance(seed, (list, tuple, np.ndarray)):
            seeds = [whole_number(f"seed[{i}]", s) for i, s in enumerate(seed)]
            if len(seeds) != self.num_envs:
                raise ValueError(f"seed: a list of {len(seeds)} seeds for {self.num_envs} envs "
                                 "(one int for all, or one per env)")
            return seeds
        return [whole_number("seed", seed)]

    def _actions(self, actions):
        a = np.asarray(actions)
        if a.dtype == _INT64:
            return a
        if a.dtype.kind not in "iu":
            raise ValueError(f"actions: dtype {a.dtype}: integer joint actions expected "
                             f"(shape ({self.num_envs},)); nothing is rounded")
        if a.dtype.kind == "u" and a.size and int(a.max()) > _INT64_MAX:
            raise ValueError(f"actions: {int(a.max())} is outside the action space, allowed "
                             f"0..{self.single_action_space.n - 1}")
        return a.astype(np.int64)

    def _info(self, masks, stepped, all_stepped=False):
        """Gymnasium's vector info (each key with its `_key` flags), as SyncVectorEnv over
        UavRelayEnv builds it: the slot keys only for envs that played a step. The arrays are
        the core's, refilled in place; the dict is new at every call (wrappers add keys)."""
        if self._templates is None:
            present, has_step = self._core.info_present, self._core.info_has_step
            base = {"action_mask": masks, "_action_mask": present}
            for key in ("slot", "episode_seed"):
                base[key], base["_" + key] = self._info_arrays[key], present
            full = dict(base)
            for key in _STEP_KEYS:
                full[key], full["_" + key] = self._info_arrays[key], has_step
            self._templates = (base, full, has_step)
        base, full, has_step = self._templates
        info = dict(full) if stepped and (all_stepped or has_step.any()) else dict(base)
        if self.copy:
            info = {k: v.copy() for k, v in info.items()}
        return info


def make_vector_env(num_envs, render_mode=None, copy=True, mask="valid", **kwargs):
    """gymnasium.make_vec("uavnav/UavRelay-v0", num_envs) (vector_entry_point): a VectorEnv
    whose arrays are copies by default, as a Gymnasium user expects, and whose
    info["action_mask"] is UavRelayEnv's (mask="valid" unless given), so that every
    vectorization mode gives the same info."""
    if render_mode is not None:
        raise ValueError(f"render_mode = {render_mode!r}: uavnav.VectorEnv renders nothing; "
                         "use vectorization_mode='sync' for rgb_array frames")
    if "max_episode_steps" in kwargs:
        raise ValueError(f"max_episode_steps = {kwargs['max_episode_steps']!r}: the episode "
                         "length is the config's scenario.horizon_slots (part of the problem)")
    return VectorEnv(num_envs, copy=copy, mask=mask, **kwargs)
