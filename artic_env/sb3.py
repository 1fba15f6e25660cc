"""A stable-baselines3 ``VecEnv`` over the batched core (no subprocesses).

    from artic_env.sb3 import make_vec_env
    venv = make_vec_env("ArticBrakeBend-v0", n_envs=64, seed=0)
    model = stable_baselines3.PPO("MlpPolicy", venv)

SB3 conventions: ``reset()`` returns observations only; ``step_wait()`` returns (obs, rewards, dones,
infos) with one info dict per environment (with ``infos="done"``, empty but for the environments that
finished); a finished environment is reset in the same step, its last observation in
``infos[i]["terminal_observation"]`` and ``infos[i]["TimeLimit.truncated"]`` true when the episode hit its
step limit rather than terminating. ``spec`` is the env's registration (``spec.id``: SB3's ``VecMonitor``
writes it into the header line of its monitor file).
"""
from __future__ import annotations

import numpy as np
from stable_baselines3.common.vec_env.base_vec_env import VecEnv

from .envs.shells import OBS_LIMIT, _row, _spaces


def _task_class(env_id: str):
    import gymnasium as gym

    import artic_env  # noqa: F401  (registers the environments)
    spec = gym.spec(env_id)
    mod, cls = spec.vector_entry_point.split(":")
    import importlib
    return getattr(importlib.import_module(mod), cls).task_cls


INFO_MODES = ("all", "done")


class ArticSB3VecEnv(VecEnv):
    def __init__(self, env_id: str, n_envs: int, seed: int | None = None, infos: str = "all", **env_kwargs):
        if infos not in INFO_MODES:
            raise ValueError(f"infos must be one of {INFO_MODES} (every environment's step info, or only those of "
                             f"environments whose episode ended in the step), got {infos!r}")
        self.infos = infos
        self.task = _task_class(env_id)(n_envs, **env_kwargs)
        obs_space, act_space = _spaces(self.task)
        self.render_mode = None
        super().__init__(n_envs, obs_space, act_space)
        self.env_id = env_id
        import gymnasium as gym
        self.spec = gym.spec(env_id)  # VecMonitor writes its id into the monitor file's header
        self._seeds: list | None = None
        self._actions = None
        self.seed(seed)

    # -- VecEnv API --------------------------------------------------------------------------
    def seed(self, seed: int | None = None):
        if seed is None:
            seeds = [int(x) for x in np.random.default_rng().integers(2 ** 62, size=self.num_envs)]
        else:
            seeds = [int(seed) + i for i in range(self.num_envs)]
        self._seeds = seeds
        return seeds

    def reset(self):
        if self._seeds is not None:
            self.task.seed(self._seeds)
            self._seeds = None
        self.task.reset_envs(np.arange(self.num_envs))
        self.reset_infos = [self.task.reset_info(i) for i in range(self.num_envs)]
        return np.clip(self.task.observe(), -OBS_LIMIT, OBS_LIMIT).astype(np.float32)

    def step_async(self, actions):
        self._actions = np.asarray(actions, dtype=np.float64).reshape(self.num_envs, -1)

    def step_wait(self):
        obs, r, term, trunc, info = self.task.step(self._actions)
        obs = np.clip(obs, -OBS_LIMIT, OBS_LIMIT).astype(np.float32)
        done = term | trunc
        if self.infos == "all":
            infos = _per_env_infos(info, self.num_envs)
        else:  # only the environments that finished (SB3's wrappers and algorithms read no other)
            infos = [{} for _ in range(self.num_envs)]
            for i in np.flatnonzero(done):
                infos[i] = {k: _row(v, int(i)) for k, v in info.items()}
        if done.any():
            idx = np.nonzero(done)[0]
            for i in idx:
                infos[i]["terminal_observation"] = obs[i].copy()
                infos[i]["TimeLimit.truncated"] = bool(trunc[i] and not term[i])
            self.task.reset_envs(idx)
            obs[idx] = np.clip(self.task.observe(rows=idx), -OBS_LIMIT, OBS_LIMIT)
        return obs, r.astype(np.float32), done, infos

    def close(self):
        pass

    def get_attr(self, attr_name, indices=None):
        return [getattr(self, attr_name) for _ in self._get_indices(indices)]

    def set_attr(self, attr_name, value, indices=None):
        setattr(self, attr_name, value)

    def env_method(self, method_name, *args, indices=None, **kwargs):
        return [getattr(self, method_name)(*args, **kwargs) for _ in self._get_indices(indices)]

    def env_is_wrapped(self, wrapper_class, indices=None):
        return [False for _ in self._get_indices(indices)]

    def get_images(self):
        from .render import Renderer
        if not hasattr(self, "_renderer"):
            self._renderer = Renderer(self.task)
        return [self._renderer.draw(0)]


def _per_env_infos(info: dict, n: int) -> list[dict]:
    """One info dict per environment from the task's batched info: what ``{k: _row(v, i)}`` gives (Python
    scalars and strings, a row array of its own per environment), built column by column."""
    keys, cols = [], []
    for k, v in info.items():
        keys.append(k)
        if isinstance(v, np.ndarray) and v.ndim == 1 and len(v) == n:
            cols.append(v.tolist())
        elif isinstance(v, np.ndarray) and v.ndim > 1 and len(v) == n:
            cols.append(list(v.copy()))  # each row a view of this step's own copy
        else:
            cols.append([_row(v, i) for i in range(n)])
    return [dict(zip(keys, vals)) for vals in zip(*cols)] if keys else [{} for _ in range(n)]


def make_vec_env(env_id: str, n_envs: int, seed: int | None = None, infos: str = "all",
                 **env_kwargs) -> ArticSB3VecEnv:
    """An SB3 VecEnv of ``n_envs`` environments stepping in one call of the batched core; environment i
    is seeded with ``seed + i``. ``infos="done"`` fills only the info dicts of environments whose episode ended
    in the step (the others are empty): what ``VecMonitor``, ``VecNormalize``, PPO, SAC and ``EvalCallback``
    read, without building every environment's info every step (``artic train`` uses it)."""
    return ArticSB3VecEnv(env_id, n_envs, seed=seed, infos=infos, **env_kwargs)
