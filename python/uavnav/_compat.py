"""Gymnasium's classes where Gymnasium is importable, else duck-typed stand-ins with the same
names, attributes and methods (Gymnasium and PettingZoo are not in Debian 12)."""
import numpy as np

try:
    import gymnasium as _gym
    from gymnasium.utils import seeding as _seeding
    from gymnasium.vector import AutoresetMode as _AutoresetMode
    from gymnasium.vector import VectorEnv as VectorEnvBase

    HAVE_GYMNASIUM = True
    EnvBase = _gym.Env
    Discrete = _gym.spaces.Discrete
    Box = _gym.spaces.Box
    MultiDiscrete = _gym.spaces.MultiDiscrete
    NEXT_STEP = _AutoresetMode.NEXT_STEP

    def np_random(seed):
        """(Generator, seed) as Gymnasium seeds an env's np_random."""
        return _seeding.np_random(seed)

except ImportError:
    HAVE_GYMNASIUM = False
    NEXT_STEP = "next_step"

    def np_random(seed):
        return np.random.default_rng(seed), -1 if seed is None else int(seed)

    class _Space:
        def __init__(self, seed=None):
            self._rng = np.random.default_rng(seed)

        def seed(self, seed=None):
            self._rng = np.random.default_rng(seed)
            return [seed]

    class Discrete(_Space):
        """Like gymnasium.spaces.Discrete: actions 0 .. n-1; masks are int8."""

        def __init__(self, n, seed=None):
            super().__init__(seed)
            self.n = int(n)
            self.shape = ()
            self.dtype = np.dtype(np.int64)
            self.start = 0

        def sample(self, mask=None):
            if mask is None:
                return np.int64(self._rng.integers(self.n))
            choices = np.flatnonzero(np.asarray(mask))
            return np.int64(self._rng.choice(choices)) if len(choices) else np.int64(0)

        def contains(self, x):
            return isinstance(x, (int, np.integer)) and 0 <= int(x) < self.n

        def __contains__(self, x):
            return self.contains(x)

        def __repr__(self):
            return f"Discrete({self.n})"

    class MultiDiscrete(_Space):
        """Like gymnasium.spaces.MultiDiscrete: one Discrete(nvec[i]) per entry."""

        def __init__(self, nvec, dtype=np.int64, seed=None):
            super().__init__(seed)
            self.nvec = np.asarray(nvec, dtype=dtype)
            self.shape = self.nvec.shape
            self.dtype = np.dtype(dtype)

        def sample(self, mask=None):
            if mask is None:
                return (self._rng.random(self.shape) * self.nvec).astype(self.dtype)
            out = np.zeros(self.shape, dtype=self.dtype)
            for i, m in enumerate(mask):
                choices = np.flatnonzero(np.asarray(m))
                out[i] = self._rng.choice(choices) if len(choices) else 0
            return out

        def contains(self, x):
            x = np.asarray(x)
            return x.shape == self.shape and bool(np.all((x >= 0) & (x < self.nvec)))

        def __contains__(self, x):
            return self.contains(x)

        def __repr__(self):
            return f"MultiDiscrete({self.nvec.tolist()})"

    class Box(_Space):
        """Like gymnasium.spaces.Box: a box [low, high]^shape of `dtype`."""

        def __init__(self, low, high, shape, dtype=np.float32, seed=None):
            super().__init__(seed)
            self.shape = tuple(shape)
            self.dtype = np.dtype(dtype)
            self.low = np.full(self.shape, low, dtype=self.dtype)
            self.high = np.full(self.shape, high, dtype=self.dtype)

        def sample(self):
            return self._rng.uniform(self.low, self.high).astype(self.dtype)

        def contains(self, x):
            x = np.asarray(x)
            return x.shape == self.shape and bool(np.all(x >= self.low) and np.all(x <= self.high))

        def __contains__(self, x):
            return self.contains(x)

        def __repr__(self):
            return f"Box({self.low.min()}, {self.high.max()}, {self.shape}, {self.dtype})"

    class _Seeded:
        """np_random / unwrapped / close, as gymnasium.Env and gymnasium.vector.VectorEnv."""

        _np_random = None
        _np_random_seed = None
        spec = None
        closed = False

        @property
        def np_random(self):
            if self._np_random is None:
                self._np_random, self._np_random_seed = np_random(None)
            return self._np_random

        @property
        def np_random_seed(self):
            if self._np_random is None:
                self._np_random, self._np_random_seed = np_random(None)
            return self._np_random_seed

        @property
        def unwrapped(self):
            return self

        def close(self, **kwargs):
            self.closed = True

    class EnvBase(_Seeded):
        metadata = {}

        def reset(self, seed=None, options=None):
            if seed is not None:
                self._np_random, self._np_random_seed = np_random(seed)

    class VectorEnvBase(_Seeded):
        metadata = {}

        def close(self, **kwargs):
            if not self.closed:
                self.close_extras(**kwargs)
            self.closed = True

        def close_extras(self, **kwargs):
            pass


def batched_box(space, n):
    """The space of n stacked observations of `space` (gymnasium's batch_space of a Box)."""
    return Box(np.float32(space.low.min()), np.float32(space.high.max()), (n, *space.shape),
               space.dtype)
