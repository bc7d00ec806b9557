"""Analysis of the PB space: PCA, per-tool centroids and variances, silhouette score."""

from __future__ import annotations

import numpy as np


def pca(values: np.ndarray, k: int = 2) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """values (N, D) -> (coordinates (N, k), components (k, D), explained variance ratio (k,))."""
    centred = values - values.mean(0)
    _, s, vt = np.linalg.svd(centred, full_matrices=False)
    var = s**2
    return centred @ vt[:k].T, vt[:k], var[:k] / max(var.sum(), 1e-30)


def silhouette(values: np.ndarray, labels: np.ndarray) -> float:
    """Mean silhouette s_i = (b_i - a_i) / max(a_i, b_i) over points (Rousseeuw 1987):
    a_i mean distance to its own cluster, b_i to the nearest other cluster. 1 = separated."""
    labels = np.asarray(labels)
    d = np.linalg.norm(values[:, None] - values[None], axis=-1)  # (N, N)
    groups = np.unique(labels)
    if len(groups) < 2:
        return float("nan")
    s = np.zeros(len(values))
    for i in range(len(values)):
        own = labels == labels[i]
        if own.sum() < 2:
            continue  # a singleton's silhouette is 0
        a = d[i, own].sum() / (own.sum() - 1)
        b = min(d[i, labels == g].mean() for g in groups if g != labels[i])
        s[i] = (b - a) / max(a, b, 1e-30)
    return float(s.mean())


def per_tool(values: np.ndarray, labels: np.ndarray) -> dict[str, dict]:
    """{tool: {n, centroid, variance}}; variance = total variance (trace of the covariance)."""
    out = {}
    for t in dict.fromkeys(labels):
        v = values[np.asarray(labels) == t]
        out[str(t)] = {"n": len(v), "centroid": v.mean(0), "variance": float(v.var(0, ddof=1).sum()) if len(v) > 1 else 0.0}
    return out
