"""Gymnasium environments. ``import artic_env`` registers them (see ``artic_env/__init__.py``)."""
from .brake_bend import ArticBrakeBendEnv, ArticBrakeBendVectorEnv, BrakeBendTask

ENV_IDS = ("ArticBrakeBend-v0",)
