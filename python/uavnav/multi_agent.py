"""A PettingZoo-style parallel view: one agent per UAV over the same core."""
import numpy as np

from .envs import Box, Discrete, UavRelayEnv


class ParallelUavRelayEnv:
    """One agent per UAV ("uav_0", ...), PettingZoo's parallel API (docs/python.md).

    Every agent observes the environment's observation and picks its own move (0 = stay,
    k = k-th neighbour); the moves form the joint action. The reward of eq. (19) is the
    team's, given to every agent. infos[agent]["action_mask"] marks the agent's valid moves.
    """

    metadata = {"name": "uavnav_parallel_v0", "render_modes": ["rgb_array"]}

    def __init__(self, config=None, seed=1, obs_mode="env"):
        self.env = UavRelayEnv(config=config, seed=seed, obs_mode=obs_mode)
        self.possible_agents = [f"uav_{u}" for u in range(self.env.num_uavs)]
        self.agents = []
        self._obs_space = self.env.observation_space
        self._act_space = Discrete(self.env.moves_per_uav)

    def observation_space(self, agent):
        return self._obs_space

    def action_space(self, agent):
        return self._act_space

    def _infos(self, info):
        moves = self.env._core.uav_moves()
        out = {}
        for u, agent in enumerate(self.possible_agents):
            mask = np.zeros(self.env.moves_per_uav, dtype=np.uint8)
            mask[:moves[u]] = 1
            out[agent] = dict(info, action_mask=mask)
        return out

    def reset(self, seed=None, options=None):
        obs, info = self.env.reset(seed=seed, options=options)
        self.agents = list(self.possible_agents)
        return {a: obs for a in self.agents}, self._infos(info)

    def step(self, actions):
        missing = [a for a in self.agents if a not in actions]
        if missing:
            raise ValueError(f"actions: no move for {missing}")
        joint = self.env._core.encode([int(actions[a]) for a in self.possible_agents])
        obs, reward, terminated, truncated, info = self.env.step(joint)
        agents = self.agents
        observations = {a: obs for a in agents}
        rewards = {a: reward for a in agents}
        terminations = {a: terminated for a in agents}
        truncations = {a: truncated for a in agents}
        infos = self._infos(info)
        if terminated or truncated:
            self.agents = []
        return observations, rewards, terminations, truncations, infos

    def render(self):
        return self.env.render()

    def close(self):
        pass
