"""Gymnasium shells over an :class:`~artic_env.envs.base.ArticTask`: a single ``Env`` (N = 1) and a
native ``VectorEnv`` (N environments in one call of the batched core, Gymnasium's three autoreset modes)."""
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
        if "max_episode_steps" not in kwargs:
            # gymnasium.make keeps its max_episode_steps argument (default: the registered value, the
            # YAML's) for the TimeLimit wrapper it adds and never passes it here: that wrapper ends the
            # episode, so make(id, max_episode_steps=800) runs 800 steps. Given to the constructor, the
            # task truncates at it itself.
            self.task.max_steps = np.iinfo(np.int64).max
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


def autoreset_mode_of(value) -> AutoresetMode:
    """An :class:`~gymnasium.vector.AutoresetMode` from the enum itself, its value ("NextStep") or its
    name in any case ("next_step", "SAME_STEP"); ValueError naming the three otherwise."""
    if isinstance(value, AutoresetMode):
        return value
    if isinstance(value, str):
        key = value.replace("-", "_").replace(" ", "_")
        for m in AutoresetMode:
            if key.upper() == m.name or value == m.value:
                return m
    raise ValueError(f"autoreset_mode must be one of {[m.name for m in AutoresetMode]} (an AutoresetMode or its "
                     f"name as a string, e.g. 'next_step'), got {value!r}")


class ArticVectorEnv(gym.vector.VectorEnv):
    """Native vector shell: all environments step in one call of the batched core.

    ``autoreset_mode`` (``gym.make_vec(id, num_envs=N, vector_kwargs={"autoreset_mode": m})`` or
    ``gym.make_vec(id, num_envs=N, autoreset_mode=m)``; also in ``metadata['autoreset_mode']``) is one of
    Gymnasium's three rules, each giving what N single environments give under ``SyncVectorEnv`` with
    the same rule:

    - ``NEXT_STEP`` (default): a step that ends an episode returns its last observation and info; the
      next ``step`` resets that environment (its action is ignored) and returns the first observation,
      reward 0, terminated and truncated false and the reset info.
    - ``SAME_STEP``: a finished environment is reset within the step; its last observation and info are
      in ``infos['final_obs']`` and ``infos['final_info']`` (masks ``_final_obs``, ``_final_info``), the
      new first observation in the batch. The top-level info of that environment keeps its last
      step's values (unlike ``SyncVectorEnv``, which puts the reset info there).
    - ``DISABLED``: no automatic reset; reset finished environments with
      ``reset(options={"reset_mask": mask})``; stepping a finished environment raises RuntimeError.

    ``reset(seed=s)`` seeds environment i with ``s + i``; ``reset()`` without a seed continues every
    environment's generator (environments never seeded draw a seed from the vector env's generator).
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 20, "autoreset_mode": AutoresetMode.NEXT_STEP}
    task_cls = None

    def __init__(self, num_envs: int = 1, render_mode: str | None = None,
                 autoreset_mode: AutoresetMode | str = AutoresetMode.NEXT_STEP, **kwargs):
        self.autoreset_mode = autoreset_mode_of(autoreset_mode)
        self.task = self.task_cls(num_envs, **kwargs)
        self.num_envs = self.task.N
        self.metadata = {**type(self).metadata, "autoreset_mode": self.autoreset_mode}
        self.single_observation_space, self.single_action_space = _spaces(self.task)
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self.render_mode = render_mode
        self._renderer = None
        self._master = np.random.default_rng()
        self._seeded = np.zeros(self.num_envs, bool)
        self._autoreset = np.zeros(self.num_envs, bool)  # finished last step (NEXT_STEP: reset in the next)
        self._needs_reset = True

    def reset(self, *, seed=None, options: dict | None = None):
        options = dict(options or {})
        mask = options.pop("reset_mask", None)
        if mask is None:
            mask = np.ones(self.num_envs, bool)
        elif not isinstance(mask, np.ndarray) or mask.dtype != np.bool_ or mask.shape != (self.num_envs,):
            raise ValueError(f"options['reset_mask'] must be a numpy bool array of shape ({self.num_envs},), got "
                             f"{mask!r}")
        elif not mask.any():
            raise ValueError("options['reset_mask'] must select at least one environment")
        if seed is None:
            seeds = [None] * self.num_envs
        elif isinstance(seed, (int, np.integer)):
            seeds = [int(seed) + i for i in range(self.num_envs)]
            self._master = np.random.default_rng(int(seed))
        else:
            seeds = list(seed)
            if len(seeds) != self.num_envs:
                raise ValueError(f"reset: {len(seeds)} seeds for {self.num_envs} environments")
        idx = np.nonzero(mask)[0]
        for i in idx:
            s = seeds[i]
            if s is None and not self._seeded[i]:
                s = int(self._master.integers(2 ** 62))
            if s is not None:
                self.task.rngs[i] = np.random.default_rng(s)
                self._seeded[i] = True
        self.task.reset_envs(idx)
        obs = np.clip(self.task.observe(), -OBS_LIMIT, OBS_LIMIT).astype(np.float32)
        if self._needs_reset or idx.size == self.num_envs:
            self._obs = obs
        else:
            self._obs[idx] = obs[idx]
        self._needs_reset = False
        self._autoreset[idx] = False
        infos: dict = {}
        for i in idx:
            infos = self._add_info(infos, self.task.reset_info(int(i)), int(i))
        return self._obs.copy(), infos

    def step(self, actions):
        if self._needs_reset:
            raise RuntimeError(f"{self.task.env_id}: call reset() before step()")
        mode = self.autoreset_mode
        a = np.array(actions, dtype=np.float64)
        pending = np.nonzero(self._autoreset)[0]
        if pending.size and mode == AutoresetMode.DISABLED:
            raise RuntimeError(f"{self.task.env_id}: environments {pending.tolist()} finished their episodes and "
                               f"autoreset_mode is DISABLED: reset them with reset(options={{'reset_mask': mask}})")
        snap = None
        if pending.size and mode == AutoresetMode.NEXT_STEP:
            # these environments are reset in this step and do not move; the batched core steps every
            # environment, so they step from a fresh start (never from a finished state) and are put back to
            # that start afterwards (their rows of the task's arrays, trail, state and frame): the episode of
            # a plain reset, sampled once
            if a.size == self.num_envs * self.task.action_size:
                a = a.reshape(self.num_envs, -1)
                a[pending] = 0.0  # their actions are ignored (as in SyncVectorEnv), even if not finite
            self.task.reset_envs(pending)
            snap = self.task.snapshot_rows(pending)
            first_obs = self.task.observe(rows=pending)
        obs, r, term, trunc, info = self.task.step(a)
        obs = np.clip(obs, -OBS_LIMIT, OBS_LIMIT).astype(np.float32)
        r = np.asarray(r, dtype=np.float64)
        if snap is not None:
            stepped = np.ones(self.num_envs, bool)
            stepped[pending] = False
            infos = self._masked_info(info, stepped)
            self.task.restore_rows(snap)
            obs[pending] = np.clip(first_obs, -OBS_LIMIT, OBS_LIMIT)
            r[pending] = 0.0
            term[pending] = False
            trunc[pending] = False
            for i in pending:
                infos = self._add_info(infos, self.task.reset_info(int(i)), int(i))
        else:
            infos = self._vector_info(info)
        done = term | trunc
        if mode == AutoresetMode.SAME_STEP and done.any():
            idx = np.nonzero(done)[0]
            final_obs = np.full(self.num_envs, None, dtype=object)
            for i in idx:
                final_obs[i] = obs[i].copy()
            infos["final_obs"], infos["_final_obs"] = final_obs, done.copy()
            infos["final_info"], infos["_final_info"] = self._masked_info(info, done), done.copy()
            self.task.reset_envs(idx)
            obs[idx] = np.clip(self.task.observe(rows=idx), -OBS_LIMIT, OBS_LIMIT)
            self._autoreset[:] = False
        else:
            self._autoreset = done.copy()
        self._obs = obs
        return obs.copy(), r, term, trunc, infos

    def _vector_info(self, info: dict) -> dict:
        """Every environment's step info, batched: the task's arrays with an all-true mask per key."""
        out = {}
        every = np.ones(self.num_envs, bool)
        for k, v in info.items():
            out[k] = v
            out[f"_{k}"] = every.copy()
        return out

    def _masked_info(self, info: dict, mask: np.ndarray) -> dict:
        """The step info of the environments in ``mask``, batched exactly as gymnasium's ``_add_info``
        builds it from each one's row (``_row``): a zero (or None) array with those rows filled and a
        mask per key; gymnasium's per-environment path for a value of a kind this does not cover."""
        if mask.all():
            return self._vector_info(info)
        idx = np.nonzero(mask)[0]
        out: dict = {}
        if idx.size == 0:
            return out
        for k, v in info.items():
            if not isinstance(v, np.ndarray) or v.ndim == 0:
                arr = None
            elif v.ndim > 1:  # rows are arrays: kept with their dtype
                arr = np.zeros(v.shape, dtype=v.dtype)
            elif v.dtype.kind in "biuf":  # rows become Python bool, int or float
                arr = np.zeros(self.num_envs, dtype={"b": bool, "i": int, "u": int, "f": float}[v.dtype.kind])
            elif v.dtype == object and all(isinstance(v[i], str) for i in idx):
                arr = np.full(self.num_envs, None, dtype=object)
            else:
                arr = None
            if arr is None:
                for i in idx:
                    out = self._add_info(out, {k: _row(v, int(i))}, int(i))
                continue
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
