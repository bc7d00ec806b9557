"""Linear probe: how well the object's image position can be read off the features.

The paper argues that the DNN's features carry the object's position and the SOM's do not;
a ridge regression from features to the object's pixel (u, v), fitted on training images and
scored on held-out ones, makes that a number: the mean pixel distance of its predictions.
"""

from __future__ import annotations

import numpy as np


def fit(features: np.ndarray, targets: np.ndarray, ridge: float = 1e-3) -> np.ndarray:
    """features (N, F), targets (N, 2) -> weights (F + 1, 2), the last row the bias."""
    X = np.hstack([features, np.ones((len(features), 1))]).astype(np.float64)
    reg = ridge * len(X) * np.eye(X.shape[1])
    reg[-1, -1] = 0.0  # the bias is not shrunk
    return np.linalg.solve(X.T @ X + reg, X.T @ targets.astype(np.float64))  # (X^T X + r I)^-1 X^T y


def error_px(weights: np.ndarray, features: np.ndarray, targets: np.ndarray) -> float:
    """Mean Euclidean distance (pixels) between predicted and true positions."""
    X = np.hstack([features, np.ones((len(features), 1))])
    return float(np.linalg.norm(X @ weights - targets, axis=1).mean())
