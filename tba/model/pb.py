"""Analysis of the PB space: PCA, per-tool centroids and variances, silhouette score."""

from __future__ import annotations

import numpy as np
from sklearn.decomposition import PCA
from sklearn.metrics import silhouette_score


def pca(values: np.ndarray, k: int = 2) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """values (N, D) -> (coordinates (N, k), components (k, D), explained variance ratio (k,))."""
    p = PCA(n_components=min(k, *values.shape)).fit(values)
    return p.transform(values), p.components_, p.explained_variance_ratio_


def silhouette(values: np.ndarray, labels: np.ndarray) -> float:
    """Mean silhouette (Rousseeuw 1987) of `values` grouped by `labels`: 1 = separated
    clusters, 0 = overlapping, < 0 = mixed. NaN with fewer than two groups."""
    labels = np.asarray(labels)
    if len(np.unique(labels)) < 2 or len(np.unique(labels)) >= len(labels):
        return float("nan")
    return float(silhouette_score(values, labels))


def per_tool(values: np.ndarray, labels: np.ndarray) -> dict[str, dict]:
    """{tool: {n, centroid, variance}}; variance = total variance (trace of the covariance)."""
    out = {}
    for t in dict.fromkeys(labels):
        v = values[np.asarray(labels) == t]
        out[str(t)] = {"n": len(v), "centroid": v.mean(0),
                       "variance": float(v.var(0, ddof=1).sum()) if len(v) > 1 else 0.0}
    return out


def motion_distances(values: np.ndarray, tool: np.ndarray, motion: np.ndarray) -> tuple[float, float]:
    """(mean PB distance between two tools' sequences of the same motion, mean PB distance
    between one tool's sequences of different motions). PB that encodes the tool rather than
    the motion makes the first large against the second."""
    same, between = [], []
    tools = list(dict.fromkeys(tool))
    by = {t: {int(k): v for k, v in zip(motion[tool == t], values[tool == t])} for t in tools}
    for i, a in enumerate(tools):
        for b in tools[i + 1:]:
            shared = sorted(set(by[a]) & set(by[b]))
            same += [np.linalg.norm(by[a][k] - by[b][k]) for k in shared]
    for t in tools:
        v = values[tool == t]
        if len(v) > 1:
            d = np.linalg.norm(v[:, None] - v[None], axis=-1)
            between.append(d[np.triu_indices(len(v), 1)])
    return (float(np.mean(same)) if same else float("nan"),
            float(np.mean(np.concatenate(between))) if between else float("nan"))
