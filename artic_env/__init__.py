"""artic-env: vectorised dynamics of articulated vehicles as Gymnasium environments.

``import artic_env`` registers the environments, so ``gymnasium.make("ArticBrakeBend-v0")`` works;
``gymnasium.make("artic_env:ArticBrakeBend-v0")`` imports this module itself.
"""
from __future__ import annotations

__version__ = "0.1.0"

_ENVS = {
    # id: (module, class prefix)
    "ArticBrakeBend-v0": ("brake_bend", "ArticBrakeBend"),
    "ArticTrailerSteer-v0": ("trailer_steer", "ArticTrailerSteer"),
    "ArticSplitBrake-v0": ("split_brake", "ArticSplitBrake"),
    "ArticLaneChange-v0": ("lane_change", "ArticLaneChange"),
    "ArticReverse-v0": ("reverse", "ArticReverse"),
}


class _SpecKwargs(dict):
    """The registered spec's (empty) kwargs, routing ``vector_kwargs={"autoreset_mode": m}`` of
    ``gymnasium.make_vec`` to the native vector env.

    Gymnasium refuses any ``vector_kwargs`` for a ``vector_entry_point`` (arguments go in ``**kwargs``:
    ``make_vec(id, num_envs=N, autoreset_mode=m)`` works as is). ``make_vec`` first pops
    ``vectorization_mode`` and then ``vector_kwargs`` from a copy of this mapping, with the caller's
    values as defaults; when the native vector env is the one being made, the ``autoreset_mode`` of the
    caller's ``vector_kwargs`` moves into the env kwargs here. Any other vector kwarg is left for
    Gymnasium to refuse; ``sync``/``async`` vectorisation gets its ``vector_kwargs`` untouched."""

    _mode = "unknown"  # make_vec's vectorization mode, once seen

    def pop(self, key, *default):
        if key == "vectorization_mode" and key not in self and default:
            self._mode = default[0]
        if (key == "vector_kwargs" and key not in self and default and isinstance(default[0], dict)
                and "autoreset_mode" in default[0]
                and (self._mode is None or getattr(self._mode, "value", self._mode) == "vector_entry_point")):
            rest = dict(default[0])
            self["autoreset_mode"] = rest.pop("autoreset_mode")
            return rest
        return super().pop(key, *default)


def _register() -> None:
    from gymnasium.envs.registration import register, registry

    from .envs.base import load_env_config

    for env_id, (mod, cls) in _ENVS.items():
        if env_id in registry:
            continue
        steps = int(load_env_config(env_id)["params"]["max_episode_steps"])
        register(id=env_id, entry_point=f"artic_env.envs.{mod}:{cls}Env",
                 vector_entry_point=f"artic_env.envs.{mod}:{cls}VectorEnv", max_episode_steps=steps,
                 kwargs=_SpecKwargs())


_register()
