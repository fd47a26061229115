"""The multi-agent view: one agent per UAV over the same core, a pettingzoo.ParallelEnv where
PettingZoo is importable (docs/python.md, "Multi-agent view")."""
import numpy as np

from ._compat import Box, Discrete
from .envs import UavRelayEnv, invalid_action_rule, whole_number

try:
    from pettingzoo import ParallelEnv as _ParallelBase
except ImportError:  # The same duck-typed API without PettingZoo.
    _ParallelBase = object


class ParallelUavRelayEnv(_ParallelBase):
    """One agent per UAV ("uav_0", ...), PettingZoo's parallel API.

    Every agent observes the environment's observation (the whole state: state() returns it
    too) and picks its own move (0 = stay, k = k-th neighbour); the moves form the joint
    action. The reward of eq. (19) is the team's, given to every agent.
    infos[agent]["action_mask"] (int8) marks the agent's valid moves. invalid_action: "stay"
    (an agent's invalid move becomes stay, flagged in infos[agent]["invalid_move"]) or
    "raise" (ValueError naming the agent).
    """

    metadata = {"name": "uavnav_parallel_v0", "render_modes": ["rgb_array"],
                "is_parallelizable": True}

    def __init__(self, config=None, seed=1, obs_mode="env", render_mode=None,
                 invalid_action="stay"):
        self._strict = invalid_action_rule(invalid_action)  # checked per agent in step()
        self.env = UavRelayEnv(config=config, seed=seed, obs_mode=obs_mode,
                               render_mode=render_mode, invalid_action="stay")
        self.render_mode = render_mode
        self.possible_agents = [f"uav_{u}" for u in range(self.env.num_uavs)]
        self.agents = []
        # One space object per agent, the same object at every call (PettingZoo's contract).
        self.observation_spaces = {a: self.env.observation_space for a in self.possible_agents}
        self.action_spaces = {a: Discrete(self.env.moves_per_uav) for a in self.possible_agents}
        self.state_space = Box(0.0, 1.0, self.env.observation_space.shape, np.float32)
        self._last_obs = None

    def __copy__(self):
        raise TypeError("ParallelUavRelayEnv cannot be copied: the copy would share the C++ "
                        "state; make another one")

    def __deepcopy__(self, memo):
        raise TypeError("ParallelUavRelayEnv cannot be deep-copied: make another one")

    def observation_space(self, agent):
        return self.observation_spaces[agent]

    def action_space(self, agent):
        return self.action_spaces[agent]

    @property
    def num_agents(self):
        return len(self.agents)

    @property
    def max_num_agents(self):
        return len(self.possible_agents)

    @property
    def unwrapped(self):
        return self

    def state(self):
        """The global state: the environment's observation (every agent sees all of it)."""
        if self._last_obs is None:
            raise RuntimeError("state: call reset() first")
        return self._last_obs

    def _moves_now(self):
        return self.env._core.uav_moves()

    def _infos(self, info, invalid=None):
        moves = self._moves_now()
        out = {}
        for u, agent in enumerate(self.possible_agents):
            mask = np.zeros(self.env.moves_per_uav, dtype=np.int8)
            mask[:moves[u]] = 1
            out[agent] = dict(info, action_mask=mask)
            if invalid is not None:
                out[agent]["invalid_move"] = bool(invalid[u])
        return out

    def reset(self, seed=None, options=None):
        obs, info = self.env.reset(seed=seed, options=options)
        self.agents = list(self.possible_agents)
        self._last_obs = obs
        return {a: obs for a in self.agents}, self._infos(info)

    def step(self, actions):
        if not self.agents:
            raise ValueError("step: the episode is over (no agents left); call reset()")
        if not isinstance(actions, dict):
            raise ValueError(f"actions = {actions!r}: a dict agent -> move expected")
        missing = [a for a in self.agents if a not in actions]
        unknown = [a for a in actions if a not in self.agents]
        if missing or unknown:
            raise ValueError(f"actions: no move for {missing}" if missing else
                             f"actions: unknown agents {unknown} (agents: {self.agents})")
        moves_now = self._moves_now()
        moves = []
        for u, agent in enumerate(self.possible_agents):
            m = whole_number(f"actions[{agent!r}]", actions[agent], 0, self.env.moves_per_uav - 1)
            if self._strict and m >= moves_now[u]:
                raise ValueError(f"actions[{agent!r}] = {m}: not a valid move now (allowed "
                                 f"0..{moves_now[u] - 1}; invalid_action = 'raise')")
            moves.append(m)
        invalid = [m >= n for m, n in zip(moves, moves_now)]
        joint = self.env._core.encode(moves)
        obs, reward, terminated, truncated, info = self.env.step(joint)
        self._last_obs = obs
        agents = self.agents
        observations = {a: obs for a in agents}
        rewards = {a: reward for a in agents}
        terminations = {a: terminated for a in agents}
        truncations = {a: truncated for a in agents}
        infos = self._infos(info, invalid)
        if terminated or truncated:
            self.agents = []
        return observations, rewards, terminations, truncations, infos

    def render(self):
        return self.env.render()

    def close(self):
        pass
