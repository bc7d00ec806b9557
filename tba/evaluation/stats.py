"""Success rates with Wilson intervals, and paired comparisons of two methods on the same goals."""

from __future__ import annotations

import numpy as np
from scipy import stats


def radius_name(r: float) -> str:
    """The metric spelling of a radius in pixels: 2 -> 'r2', 2.5 -> 'r2.5', 0.5 -> 'r0.5'."""
    return f"r{r:g}"


def wilson(successes: int, n: int, level: float = 0.95) -> tuple[float, float]:
    """Wilson score interval of a binomial proportion (NaN, NaN) for n = 0."""
    if n == 0:
        return float("nan"), float("nan")
    ci = stats.binomtest(int(successes), int(n)).proportion_ci(level, method="wilson")
    return float(ci.low), float(ci.high)


def success_curve(errors: np.ndarray, radii) -> list[tuple[float, float, float, float]]:
    """[(R, rate, low, high)] of error <= R over goals, Wilson 95 % bounds."""
    errors = np.asarray(errors, float)
    out = []
    for r in radii:
        k = int(np.sum(errors <= r))
        out.append((float(r), k / len(errors) if len(errors) else float("nan"), *wilson(k, len(errors))))
    return out


def mcnemar(a: np.ndarray, b: np.ndarray) -> tuple[float, int, int]:
    """Exact McNemar test of paired successes a, b (bool, same goals): (two-sided p, goals only
    a reached, goals only b reached). Ties (both or neither) carry no information."""
    a, b = np.asarray(a, bool), np.asarray(b, bool)
    only_a, only_b = int(np.sum(a & ~b)), int(np.sum(~a & b))
    if only_a + only_b == 0:
        return 1.0, 0, 0
    return float(stats.binomtest(only_a, only_a + only_b, 0.5).pvalue), only_a, only_b


def paired_bootstrap(a: np.ndarray, b: np.ndarray, draws: int = 2000, seed: int = 0) -> tuple[float, float]:
    """95 % interval of rate(a) - rate(b) by resampling goals (pairs kept together)."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    if len(a) == 0:
        return float("nan"), float("nan")
    idx = np.random.default_rng(seed).integers(0, len(a), size=(draws, len(a)))
    diff = a[idx].mean(1) - b[idx].mean(1)
    return float(np.quantile(diff, 0.025)), float(np.quantile(diff, 0.975))
