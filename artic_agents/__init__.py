"""Source-checkout alias of ``agents/`` (training, evaluation and the shipped models).

An installed wheel carries ``agents/`` itself under this name (``pyproject.toml`` ``package-dir``), so
``from artic_agents.evaluate import evaluate`` works the same from the repository and from the wheel.
"""
from pathlib import Path

__path__ = [str(Path(__file__).resolve().parent.parent / "agents")]
