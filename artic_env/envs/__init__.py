"""Gymnasium environments. ``import artic_env`` registers them (see ``artic_env/__init__.py``)."""
from .brake_bend import ArticBrakeBendEnv, ArticBrakeBendVectorEnv, BrakeBendTask
from .lane_change import ArticLaneChangeEnv, ArticLaneChangeVectorEnv, LaneChangeTask
from .reverse import ArticReverseEnv, ArticReverseVectorEnv, ReverseTask
from .split_brake import ArticSplitBrakeEnv, ArticSplitBrakeVectorEnv, SplitBrakeTask
from .trailer_steer import ArticTrailerSteerEnv, ArticTrailerSteerVectorEnv, TrailerSteerTask

ENV_IDS = ("ArticBrakeBend-v0", "ArticTrailerSteer-v0", "ArticSplitBrake-v0", "ArticLaneChange-v0", "ArticReverse-v0")
