"""YAML reading with YAML 1.2 numbers: ``1e6`` and ``-2.5E-3`` are floats (YAML 1.1, PyYAML's default,
reads an exponent without a decimal point as a string)."""
from __future__ import annotations

import re

import yaml


class Loader(yaml.SafeLoader):
    """``yaml.SafeLoader`` that also reads ``1e6``-style numbers as floats."""


Loader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"^[-+]?(?:[0-9][0-9_]*)(?:\.[0-9_]*)?[eE][-+]?[0-9]+$"),
    list("-+0123456789"))


def load(stream):
    """``yaml.safe_load`` with YAML 1.2 exponent numbers."""
    return yaml.load(stream, Loader=Loader)  # noqa: S506 (a SafeLoader subclass)
