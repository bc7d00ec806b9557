"""Intervals over seeds that stay inside each quantity's range, and the paired tests behind
the report's "beats" claims (docs/method.md, "The report's statistics").

A seed replicates the whole pipeline, babbling included, so a number's interval is over seeds:
Student-t on the scale where the quantity is unbounded, mapped back,

    rates, shares, p-values in [0, 1]:          y = logit(x)
    errors, distances, variances >= 0:          y = log(x)
    silhouettes, correlations, rate gaps:       y = atanh(x) = logit((1 + x) / 2) / 2   (in [-1, 1])
    lo, hi = g^-1(mean(y) -+ t_{0.975, n-1} sd(y) / sqrt(n)),

so "87..103 %" cannot happen. Values on a bound are moved EDGE inside it first (a rate of 0 or
1 is one goal in a thousand from it). Every quantity the report holds declares its range in
RANGES, found by its name; a quantity that matches none is an error, not a silent Student-t.
"""

from __future__ import annotations

import re

import numpy as np
import pandas as pd
from scipy import stats as sps

UNIT, NONNEG, SIGNED, FREE = (0.0, 1.0), (0.0, np.inf), (-1.0, 1.0), (-np.inf, np.inf)
EDGE = 1e-3
# quantity name (numbers.csv) -> its range; the first pattern that matches decides
RANGES = (
    (r"compare\..*\.diff(_lo|_hi)?$|.*_minus_.*\.diff(_lo|_hi)?$", SIGNED),  # a gap of two rates
    (r".*\.(p|p_holm)$", UNIT),
    (r".*success.*|.*share.*|tool_id_(accuracy|chance)$", UNIT),
    (r"silhouette\..*|rho$", SIGNED),
    (r".*mse.*|.*_px(\..*)?$|.*_x_stays(\..*)?$|variance\..*|centroid_distance\..*|.*_rad\..*|goals\..*|same_motion_ratio\..*"
     r"|cm_per_px", NONNEG),
)


def bounds(quantity: str) -> tuple[float, float]:
    """The range of a numbers.csv quantity (RANGES)."""
    for pattern, rng in RANGES:
        if re.fullmatch(pattern, quantity):
            return rng
    raise KeyError(f"quantity {quantity!r} declares no range: add its pattern to tba/report/intervals.py RANGES")


def _to(x: np.ndarray, rng: tuple[float, float]) -> np.ndarray:
    lo, hi = rng
    if rng == FREE:
        return x
    if np.isinf(hi):  # [lo, inf): log of the distance from the bound
        return np.log(np.maximum(x - lo, EDGE * max(np.max(np.abs(x - lo)), 1e-300)))
    u = np.clip((x - lo) / (hi - lo), EDGE, 1 - EDGE)  # onto (0, 1)
    return np.log(u / (1 - u))


def _back(y: float, rng: tuple[float, float]) -> float:
    lo, hi = rng
    if rng == FREE:
        return y
    if np.isinf(hi):
        return lo + float(np.exp(y))
    return lo + (hi - lo) / (1 + float(np.exp(-y)))


def over_seeds(values, rng: tuple[float, float] = FREE) -> tuple[float, float, float]:
    """(mean, lo, hi): the mean over independent replicates and its 95 % interval, Student-t
    on the scale where `rng` is unbounded; NaN bounds for one replicate."""
    v = np.asarray([x for x in values if np.isfinite(x)], float)
    if len(v) == 0:
        return float("nan"), float("nan"), float("nan")
    m = float(v.mean())
    if len(v) < 2:
        return m, float("nan"), float("nan")
    y = _to(v, rng)
    half = float(sps.t.ppf(0.975, len(v) - 1) * y.std(ddof=1) / np.sqrt(len(v)))
    lo, hi = _back(float(y.mean()) - half, rng), _back(float(y.mean()) + half, rng)
    return m, min(lo, m), max(hi, m)  # the mean of the raw values can sit just outside a skewed back-map


def paired_over_seeds(a: pd.Series, b: pd.Series) -> float:
    """Two-sided p of a paired t-test over seeds (a, b indexed by seed): NaN below 2 pairs."""
    d = (a - b.reindex(a.index)).dropna()
    if len(d) < 2:
        return float("nan")
    if np.allclose(d, d.iloc[0]):  # no spread: every seed the same gap (p 0 if one, 1 if none)
        return 0.0 if d.iloc[0] != 0 else 1.0
    return float(sps.ttest_1samp(d.to_numpy(float), 0.0).pvalue)


def errorbar(rng: tuple[float, float]):
    """A seaborn errorbar function drawing over_seeds' interval of a quantity of range rng."""
    def interval(values) -> tuple[float, float]:
        m, lo, hi = over_seeds(values, rng)
        return (lo, hi) if np.isfinite(lo) else (m, m)
    return interval
