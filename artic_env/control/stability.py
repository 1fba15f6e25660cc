"""Classical stability controllers acting through the environments' action spaces (batched).

Each is a small object: ``ctrl = EBS(env)``, ``action = ctrl(obs)``, ``ctrl.reset(mask)`` at episode
starts. They read only the observation, as a learned policy would.
"""
from __future__ import annotations

import numpy as np


class PlainDriver:
    """No assistance: zero action (the driver's pedal goes straight to the brakes)."""

    name = "driver"

    def __init__(self, env):
        self.shape = env.action_space.shape

    def reset(self, mask=None):
        pass

    def __call__(self, obs):
        return np.zeros((np.shape(obs)[0],) + tuple(self.shape[-1:]), dtype=np.float32)


class EBS:
    """Electronic braking system: wheel-slip control per brake group. An integral controller moves each
    group's brake multiplier m (action = m - 1) so that the group's mean slip approaches ``target``
    (about -0.12: braking near the peak of the force curve while keeping lateral grip); a group
    slipping less than the target gets the full driver demand."""

    name = "ebs"

    def __init__(self, env, target: float = -0.12, gain: float = 2.0):
        task = env.unwrapped.task if hasattr(env, "unwrapped") else env.task
        self.slip = task.obs_slices["group_slip"]
        self.first = self.slip.start - 0
        self.n = task.G
        self.target = target
        self.gain = gain
        self.m = None

    def reset(self, mask=None):
        if self.m is not None:
            if mask is None:
                self.m[:] = 1.0
            else:
                self.m[np.asarray(mask)] = 1.0

    def __call__(self, obs):
        obs = np.atleast_2d(obs)
        if self.m is None or self.m.shape[0] != obs.shape[0]:
            self.m = np.ones((obs.shape[0], self.n))
        slip = obs[:, self.slip]
        self.m = np.clip(self.m + self.gain * (slip - self.target), 0.0, 1.0)
        a = np.zeros((obs.shape[0], 1 + self.n), dtype=np.float32)
        a[:, 1:] = self.m - 1.0
        return a
