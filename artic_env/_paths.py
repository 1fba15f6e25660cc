"""Where the data files are, from a source checkout and from an installed wheel.

The repository keeps ``configs/`` and ``agents/`` at its top level; the wheel installs them as
``artic_env/configs/`` (package data) and as the package ``artic_agents`` (``pyproject.toml``
``package-dir``). A source checkout imports ``artic_agents`` through the alias package of that name at
the repository's top level, whose path is ``agents/``.
"""
from __future__ import annotations

from pathlib import Path

_HERE = Path(__file__).resolve().parent


def _config_dir() -> Path:
    for cand in (_HERE / "configs", _HERE.parent / "configs"):  # wheel, then source checkout
        if (cand / "vehicles").is_dir():
            return cand
    raise RuntimeError(f"artic_env: no configs/ folder beside {_HERE} or its parent: broken installation")


CONFIG_DIR = _config_dir()


def model_dir() -> Path:
    """The shipped models (``agents/models/`` in the repository, ``artic_agents/models/`` installed)."""
    import artic_agents
    return Path(list(artic_agents.__path__)[0]) / "models"
