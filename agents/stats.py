"""Interval estimates for evaluations: the percentile bootstrap, stratified as rliable does, and the IQM.

rliable (Agarwal et al. 2021, "Deep RL at the edge of the statistical precipice") is the reference; it is not
a dependency (it pulls in arch, pandas and seaborn). What is the same: a score matrix of shape (runs, tasks)
is resampled with replacement *within each task* (the strata: every resample keeps each task's number of
runs), the statistic is computed on each resample, and the 95 % interval is the 2.5 and 97.5 percentiles of
those statistics; the IQM is the mean of the middle 50 % of all scores (``scipy.stats.trim_mean`` at 0.25,
as rliable computes it). Here the strata are labels per row (``strata``), so one environment's episodes
(one stratum) give the plain percentile bootstrap over episodes, and the seeds of ``artic train --seeds``
(one environment) the bootstrap over seeds.

A percentile interval of a rate collapses to a point when every episode agrees (0 or n successes); the
Wilson interval of ``agents.evaluate.wilson_interval`` does not, and ``artic evaluate`` reports both.
"""
from __future__ import annotations

from typing import Callable

import numpy as np

LEVEL = 0.95
# elements of one resample block (resamples x rows): memory stays bounded for 100,000 episodes
_BLOCK = 4_000_000


def iqm(x, axis=None) -> np.ndarray | float:
    """Interquartile mean: the mean after cutting ``floor(n / 4)`` values from each end (along ``axis``, or of
    all values); fewer than 4 values are all kept, so the IQM of 3 seeds is their mean."""
    from scipy.stats import trim_mean
    return trim_mean(np.asarray(x, dtype=float), 0.25, axis=axis)


def _check(x: np.ndarray, strata, reps: int, level: float) -> list[np.ndarray]:
    if x.shape[0] == 0:
        raise ValueError("bootstrap: no values")
    if not isinstance(reps, (int, np.integer)) or reps < 1:
        raise ValueError(f"bootstrap: reps must be a positive integer, got {reps!r}")
    if not 0 < level < 1:
        raise ValueError(f"bootstrap: level must be within (0, 1), got {level!r}")
    if strata is None:
        return [np.arange(x.shape[0])]
    strata = np.asarray(strata)
    if strata.shape != (x.shape[0],):
        raise ValueError(f"bootstrap: strata has shape {strata.shape}, expected one label per row ({x.shape[0]},)")
    return [np.nonzero(strata == s)[0] for s in np.unique(strata)]


def _resample_rows(groups: list[np.ndarray], n: int, reps: int, rng: np.random.Generator) -> np.ndarray:
    """(reps, n) row indices: each stratum's rows drawn with replacement from that stratum."""
    idx = np.empty((reps, n), dtype=np.int64)
    k = 0
    for g in groups:
        idx[:, k:k + g.size] = g[rng.integers(0, g.size, size=(reps, g.size))]
        k += g.size
    return idx


def bootstrap_mean_ci(x, strata=None, reps: int = 2000, level: float = LEVEL, seed: int = 0) -> list:
    """Percentile bootstrap interval of the mean of each column of ``x`` ((n,) or (n, m)): a list of
    [low, high] per column (one pair for a 1-d ``x``). NaN values are left out of each resample's mean (a metric
    defined on some episodes only, e.g. the stopping distance of the successful stops); a column without any
    finite value, or whose resamples all lack one, gets None."""
    x = np.asarray(x, dtype=float)
    flat = x.ndim == 1
    x2 = x[:, None] if flat else x
    if x2.ndim != 2:
        raise ValueError(f"bootstrap_mean_ci: expected a 1-d or 2-d array, got shape {x.shape}")
    groups = _check(x2, strata, reps, level)
    n, m = x2.shape
    ok = np.isfinite(x2)
    v = np.where(ok, x2, 0.0)
    rng = np.random.default_rng(seed)
    means = np.empty((reps, m))
    block = max(1, _BLOCK // n)
    for r0 in range(0, reps, block):
        c = min(block, reps - r0)
        idx = _resample_rows(groups, n, c, rng)
        # how often each row was drawn, per resample: a (c, n) count matrix, then sums as matrix products
        counts = np.bincount((idx + n * np.arange(c)[:, None]).ravel(), minlength=c * n).reshape(c, n)
        counts = counts.astype(float)
        with np.errstate(invalid="ignore", divide="ignore"):
            means[r0:r0 + c] = (counts @ v) / (counts @ ok)
    q = [(1 - level) / 2, (1 + level) / 2]
    out = []
    for j in range(m):
        col = means[:, j]
        col = col[np.isfinite(col)]
        out.append(None if col.size == 0 else [float(a) for a in np.quantile(col, q)])
    return out[0] if flat else out


def bootstrap_ci(x, statistic: Callable = iqm, strata=None, reps: int = 50_000, level: float = LEVEL,
                 seed: int = 0) -> list[float]:
    """Percentile bootstrap interval [low, high] of ``statistic`` of the values ``x`` (n,), resampled within
    each stratum; ``statistic(sample, axis=1)`` gets a (resamples, n) block (``iqm``, ``np.mean``,
    ``np.median`` work as they are). rliable's default of 50,000 resamples."""
    x = np.asarray(x, dtype=float)
    if x.ndim != 1:
        raise ValueError(f"bootstrap_ci: expected a 1-d array, got shape {x.shape}")
    if not np.isfinite(x).all():
        raise ValueError("bootstrap_ci: the values must be finite")
    groups = _check(x, strata, reps, level)
    n = x.shape[0]
    rng = np.random.default_rng(seed)
    stats = np.empty(reps)
    block = max(1, _BLOCK // n)
    for r0 in range(0, reps, block):
        c = min(block, reps - r0)
        stats[r0:r0 + c] = statistic(x[_resample_rows(groups, n, c, rng)], axis=1)
    return [float(a) for a in np.quantile(stats, [(1 - level) / 2, (1 + level) / 2])]
