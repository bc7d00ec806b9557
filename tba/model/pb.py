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


# the planted tool effect: each centroid this many within-tool SDs from the centre (as clear as the paper's Fig. 14)
PLANTED_SD = 3.0


def planted_silhouette(values: np.ndarray, labels: np.ndarray, sds: float = PLANTED_SD) -> float:
    """The positive control of a "PB does not cluster by tool" finding: the silhouette of the
    same rows after planting a tool effect of known size. Each row keeps its scatter about its
    tool's centroid (values - centroid_t); the K centroids are put on a circle of radius sds * s
    in the plane of the rows' first two principal axes, s the within-tool RMS distance to the
    centroid per dimension: x' = x - c_t + c + sds * s * (cos 2 pi k / K u1 + sin 2 pi k / K u2).
    A silhouette that sees this effect and not the measured one says the tools do not separate;
    one that misses both says nothing."""
    labels = np.asarray(labels)
    tools = list(dict.fromkeys(labels))
    if len(tools) < 2:
        return float("nan")
    cen = {t: values[labels == t].mean(0) for t in tools}
    scatter = values - np.stack([cen[t] for t in labels])  # (N, P) each row about its tool's centroid
    s = float(np.sqrt((scatter ** 2).sum(1).mean() / values.shape[1]))
    _, axes, _ = pca(values, min(2, values.shape[1]))  # (2, P) principal axes
    u1, u2 = axes[0], axes[1] if len(axes) > 1 else np.zeros_like(axes[0])
    angle = {t: 2 * np.pi * k / len(tools) for k, t in enumerate(tools)}
    offset = np.stack([np.cos(angle[t]) * u1 + np.sin(angle[t]) * u2 for t in labels])  # (N, P)
    return silhouette(values.mean(0) + scatter + sds * s * offset, labels)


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
