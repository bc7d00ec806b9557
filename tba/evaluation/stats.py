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


# Goals of one goal set share their episode across tools: episode i of a pose has the same arm
# motion and object start for all seven tools, so pooled ("all") rates and paired comparisons
# resample, or flip, whole episodes (clusters), never single rows.
def cluster_rate_interval(success: np.ndarray, clusters: np.ndarray, draws: int = 2000,
                          seed: int = 0) -> tuple[float, float]:
    """95 % percentile interval of a success rate by resampling clusters with replacement."""
    s = np.asarray(success, float)
    ids, inv = np.unique(clusters, return_inverse=True)
    if len(ids) < 2:
        return float("nan"), float("nan")
    hits, size = np.bincount(inv, s, len(ids)), np.bincount(inv, minlength=len(ids)).astype(float)
    pick = np.random.default_rng(seed).integers(0, len(ids), size=(draws, len(ids)))
    rate = hits[pick].sum(1) / size[pick].sum(1)  # rate of each resampled goal set
    return float(np.quantile(rate, 0.025)), float(np.quantile(rate, 0.975))


def cluster_paired(a: np.ndarray, b: np.ndarray, clusters: np.ndarray, draws: int = 10000,
                   seed: int = 0) -> tuple[float, float, float]:
    """(two-sided p, diff_lo, diff_hi) for rate(a) - rate(b) on paired goals grouped in
    clusters. p: a sign-flip test that swaps the two methods' labels on whole clusters
    (exact under exchangeability within a cluster); the interval: cluster bootstrap."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    ids, inv = np.unique(clusters, return_inverse=True)
    d = np.bincount(inv, a - b, len(ids))  # (C,) each cluster's summed difference
    size = np.bincount(inv, minlength=len(ids)).astype(float)
    rng = np.random.default_rng(seed)
    observed = abs(d.sum())
    flips = rng.choice((-1.0, 1.0), size=(draws, len(ids)))
    p = (1 + np.sum(np.abs(flips @ d) >= observed - 1e-12)) / (draws + 1)
    pick = rng.integers(0, len(ids), size=(2000, len(ids)))
    diff = d[pick].sum(1) / size[pick].sum(1)
    return float(min(p, 1.0)), float(np.quantile(diff, 0.025)), float(np.quantile(diff, 0.975))


def holm(p: dict[str, float]) -> dict[str, float]:
    """Holm's step-down adjustment of a family of p-values (name -> p): the k-th smallest of
    m is multiplied by m - k + 1, made monotone, capped at 1 (Holm 1979)."""
    names = sorted(p, key=p.get)
    out, running = {}, 0.0
    for k, name in enumerate(names):
        running = max(running, min(1.0, (len(names) - k) * p[name]))
        out[name] = running
    return out
