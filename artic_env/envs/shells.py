"""Gymnasium shells over an :class:`~artic_env.envs.base.ArticTask`: a single ``Env`` (N = 1) and a
native ``VectorEnv`` (N environments in one call of the batched core, autoreset in the same step)."""
from __future__ import annotations

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from gymnasium.vector import AutoresetMode
from gymnasium.vector.utils import batch_space

OBS_LIMIT = 10.0  # observations are normalised and clipped to +-10


def _row(v, i: int = 0):
    """Environment i's entry of a batched info value, as a plain Python value or a small array."""
    if isinstance(v, np.ndarray):
        x = v[i]
        if isinstance(x, np.ndarray):
            return x.copy()
        return x.item() if isinstance(x, np.generic) else x
    return v


def _spaces(task):
    obs = spaces.Box(-OBS_LIMIT, OBS_LIMIT, (task.observation_size,), np.float32)
    act = spaces.Box(-1.0, 1.0, (task.action_size,), np.float32)
    return obs, act


class ArticEnv(gym.Env):
    """Single-environment shell; subclasses set ``task_cls``."""

    metadata = {"render_modes": ["rgb_array", "human"], "render_fps": 20}
    task_cls = None

    def __init__(self, render_mode: str | None = None, **kwargs):
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be one of {self.metadata['render_modes']}, got {render_mode!r}")
        self.task = self.task_cls(1, **kwargs)
        self.observation_space, self.action_space = _spaces(self.task)
        self.render_mode = render_mode
        self._renderer = None
        self._needs_reset = True

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        if seed is not None:
            self.task.seed([seed])
        elif self._needs_reset and not getattr(self, "_seeded_once", False):
            self.task.seed([int(self.np_random.integers(2 ** 62))])
        self._seeded_once = True
        self.task.reset_envs([0])
        self._needs_reset = False
        if self._renderer is not None:
            self._renderer.reset()
        obs = np.clip(self.task.observe()[0], -OBS_LIMIT, OBS_LIMIT).astype(np.float32)
        if self.render_mode == "human":
            self.render()
        return obs, self.task.reset_info(0)

    def step(self, action):
        if self._needs_reset:
            raise RuntimeError(f"{self.task.env_id}: call reset() before step()")
        obs, r, term, trunc, info = self.task.step(np.asarray(action, dtype=np.float64).reshape(1, -1))
        info0 = {k: _row(v) for k, v in info.items()}
        if self.render_mode == "human":
            self.render()
        return (np.clip(obs[0], -OBS_LIMIT, OBS_LIMIT).astype(np.float32), float(r[0]), bool(term[0]),
                bool(trunc[0]), info0)

    def render(self):
        if self.render_mode is None:
            gym.logger.warn("render() called without a render_mode")
            return None
        from ..render import Renderer
        if self._renderer is None:
            self._renderer = Renderer(self.task, human=self.render_mode == "human")
        frame = self._renderer.draw(0)
        return None if self.render_mode == "human" else frame

    def close(self):
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None


class ArticVectorEnv(gym.vector.VectorEnv):
    """Native vector shell: all environments step in one call of the batched core. Autoreset happens in
    the same step (``metadata['autoreset_mode']``): a finished environment's last observation and info
    are in ``infos['final_obs']`` and ``infos['final_info']``, its new first observation in the batch."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 20, "autoreset_mode": AutoresetMode.SAME_STEP}
    task_cls = None

    def __init__(self, num_envs: int = 1, render_mode: str | None = None, **kwargs):
        self.task = self.task_cls(num_envs, **kwargs)
        self.num_envs = self.task.N
        self.single_observation_space, self.single_action_space = _spaces(self.task)
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self.render_mode = render_mode
        self._renderer = None
        self._master = np.random.default_rng()

    def reset(self, *, seed=None, options: dict | None = None):
        if seed is None:
            seeds = [int(x) for x in self._master.integers(2 ** 62, size=self.num_envs)]
        elif isinstance(seed, (int, np.integer)):
            seeds = [int(seed) + i for i in range(self.num_envs)]
            self._master = np.random.default_rng(seed)
        else:
            seeds = list(seed)
            if len(seeds) != self.num_envs:
                raise ValueError(f"reset: {len(seeds)} seeds for {self.num_envs} environments")
        self.task.seed(seeds)
        self.task.reset_envs(np.arange(self.num_envs))
        obs = np.clip(self.task.observe(), -OBS_LIMIT, OBS_LIMIT).astype(np.float32)
        return obs, self._vector_info({k: np.stack([self.task.reset_info(i)[k] for i in range(self.num_envs)])
                                       for k in self.task.reset_info(0)})

    def _vector_info(self, info: dict) -> dict:
        out = {}
        for k, v in info.items():
            out[k] = v
            out[f"_{k}"] = np.ones(self.num_envs, bool)
        return out

    def step(self, actions):
        obs, r, term, trunc, info = self.task.step(np.asarray(actions, dtype=np.float64))
        obs = np.clip(obs, -OBS_LIMIT, OBS_LIMIT).astype(np.float32)
        infos = self._vector_info(info)
        done = term | trunc
        if done.any():
            idx = np.nonzero(done)[0]
            final_info = self._final_info(info, idx)
            if final_info is None:  # an info value of a kind without a batched rule: gymnasium's per-env path
                for i in idx:
                    row = {k: _row(v, int(i)) for k, v in info.items()}
                    infos = self._add_info(infos, {"final_obs": obs[i].copy(), "final_info": row}, int(i))
            else:
                final_obs = np.full(self.num_envs, None, dtype=object)
                for i in idx:
                    final_obs[i] = obs[i].copy()
                infos["final_obs"], infos["_final_obs"] = final_obs, done.copy()
                infos["final_info"], infos["_final_info"] = final_info, done.copy()
            self.task.reset_envs(idx)
            obs[idx] = np.clip(self.task.observe()[idx], -OBS_LIMIT, OBS_LIMIT)
        return obs, r, term, trunc, infos

    def _final_info(self, info: dict, idx: np.ndarray) -> dict | None:
        """``infos['final_info']`` for the finished environments ``idx``, batched: exactly what
        gymnasium's ``_add_info`` builds from each one's row (``_row``), i.e. a zero (or None) array
        with those rows filled and a mask per key. None if a value is of a kind this does not cover."""
        mask = np.zeros(self.num_envs, bool)
        mask[idx] = True
        out = {}
        for k, v in info.items():
            if not isinstance(v, np.ndarray) or v.ndim == 0:
                return None
            if v.ndim > 1:  # rows are arrays: kept with their dtype
                arr = np.zeros(v.shape, dtype=v.dtype)
            elif v.dtype.kind in "biuf":  # rows become Python bool, int or float
                arr = np.zeros(self.num_envs, dtype={"b": bool, "i": int, "u": int, "f": float}[v.dtype.kind])
            elif v.dtype == object and all(isinstance(v[i], str) for i in idx):
                arr = np.full(self.num_envs, None, dtype=object)
            else:
                return None
            arr[idx] = v[idx]
            out[k], out[f"_{k}"] = arr, mask.copy()
        return out

    def render(self):
        if self.render_mode is None:
            return None
        from ..render import Renderer
        if self._renderer is None:
            self._renderer = Renderer(self.task)
        return self._renderer.draw(0)

    def close_extras(self, **kwargs):
        if self._renderer is not None:
            self._renderer.close()
