"""The built-in vehicles' PBS measures against published assessments (issue 13, point 3).

The published values, their sources and the expected result of every comparison are in
``configs/pbs/published.yaml``; the table and the investigation of each disagreement in ``docs/pbs-published.md``.
A fleet is n published vehicles of one class; its band for a measure is ``[min - d, max + d]`` with
``d = max((max - min) / (n - 1), step)``: the unbiased estimate of how far a uniform population reaches beyond
the extremes of n draws from it, and at least the source's reporting step. Our raw value is rounded as the
source rounds before it is compared. A vehicle's network level is the lowest PBS level reached over the
file's ``network_level_measures`` (the au-pbs scheme's limits).

``python -m artic_env.pbs_published CARD.json ...`` prints the comparison of ``artic pbs --json`` cards (laden
values) as a Markdown table.
"""
from __future__ import annotations

import json
import math
import sys
from dataclasses import dataclass

from ._paths import CONFIG_DIR

PUBLISHED = CONFIG_DIR / "pbs" / "published.yaml"
RESULTS = ("agrees", "above", "below")
_EPS = 1e-9


def load_published(path=PUBLISHED) -> dict:
    from ._yaml import load
    with open(path) as f:
        return load(f.read())


def round_as_source(value: float, spec: dict) -> float:
    """``value`` rounded to the source's step in the source's direction (``up`` or ``down``)."""
    q = value / float(spec["step"])
    q = math.ceil(q - _EPS) if spec["direction"] == "up" else math.floor(q + _EPS)
    return round(q * float(spec["step"]), 10)


@dataclass
class Band:
    lo: float
    hi: float
    fleet_min: float
    fleet_max: float
    n: int
    d: float


def fleet_band(pub: dict, fleet: str, measure: str) -> Band:
    """The band of ``fleet`` (a key of ``fleets``) for our ``measure`` name."""
    spec = pub["measures"][measure]
    vals = [float(v[spec["key"]]) for v in pub["fleets"][fleet]["vehicles"].values() if spec["key"] in v]
    if len(vals) < 2:
        raise ValueError(f"{fleet}: fewer than two published values of {spec['key']}")
    lo, hi, n = min(vals), max(vals), len(vals)
    d = max((hi - lo) / (n - 1), float(spec["step"]))
    return Band(lo - d, hi + d, lo, hi, n, d)


def compare(pub: dict, fleet: str, measure: str, value: float) -> tuple[str, float, Band]:
    """(result, our value rounded as the source rounds, band)."""
    band = fleet_band(pub, fleet, measure)
    v = round_as_source(value, pub["measures"][measure])
    res = "below" if v < band.lo - _EPS else "above" if v > band.hi + _EPS else "agrees"
    return res, v, band


def network_level(values: dict, pub: dict, cfg: dict | None = None) -> str:
    """The lowest au-pbs level over ``pub['network_level_measures']`` of ``values`` (measure -> raw value)."""
    from . import pbs
    cfg = cfg or pbs.load_scheme("au-pbs")
    levels = []
    for name in pub["network_level_measures"]:
        v = pbs.round_value(name, values[name], cfg)
        levels.append(pbs.level_of(v, pbs.limits_for(name, cfg), cfg["measures"][name]["sense"]))
    return pbs.overall_level(levels)


def _laden(entry: dict):
    v = entry.get("value")
    return v.get("laden") if isinstance(v, dict) else v


def table(cards: list[dict], pub: dict | None = None) -> str:
    """Markdown table of the comparisons of the cards' vehicles (laden values of ``artic pbs --json`` cards)."""
    pub = pub or load_published()
    rows = ["| vehicle | measure | ours (as reported) | published fleet (n) | band | result | expected |",
            "|---|---|---|---|---|---|---|"]
    by_vehicle = {c["vehicle"]: c for c in cards}
    for comp in pub["comparisons"]:
        c = by_vehicle.get(comp["vehicle"])
        if c is None:
            continue
        for measure, exp in comp["expect"].items():
            raw = _laden(c["measures"][measure])
            res, v, b = compare(pub, comp["fleet"], measure, raw)
            rows.append(f"| {comp['vehicle']} | `{measure}` | {v:g} | {b.fleet_min:g}-{b.fleet_max:g} ({b.n}) | "
                        f"{b.lo:.3g}-{b.hi:.3g} | {res} | {exp['result']} |")
    return "\n".join(rows)


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if not argv:
        print("usage: python -m artic_env.pbs_published CARD.json [CARD.json ...] (artic pbs --json cards)",
              file=sys.stderr)
        return 2
    cards = []
    for p in argv:
        with open(p) as f:
            cards.append(json.load(f))
    print(table(cards))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
