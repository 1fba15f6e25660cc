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


def _register() -> None:
    import yaml
    from gymnasium.envs.registration import register, registry

    from .vehicles import CONFIG_DIR

    for env_id, (mod, cls) in _ENVS.items():
        if env_id in registry:
            continue
        with open(CONFIG_DIR / "envs" / f"{env_id}.yaml") as f:
            steps = int(yaml.safe_load(f)["params"]["max_episode_steps"])
        register(id=env_id, entry_point=f"artic_env.envs.{mod}:{cls}Env",
                 vector_entry_point=f"artic_env.envs.{mod}:{cls}VectorEnv", max_episode_steps=steps)


_register()
