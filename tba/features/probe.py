"""Linear probe: how well the object's image position can be read off the features.

The paper argues that the DNN's features carry the object's position and the SOM's do not;
a ridge regression from features to the object's pixel (u, v), fitted on training images and
scored on held-out ones, makes that a number: the mean pixel distance of its predictions.
"""

from __future__ import annotations

import numpy as np
from sklearn.linear_model import Ridge


def fit(features: np.ndarray, targets: np.ndarray, ridge: float = 1e-3) -> Ridge:
    """Ridge regression features (N, F) -> targets (N, 2), penalty ridge * N (the bias unpenalised)."""
    return Ridge(alpha=ridge * len(features)).fit(features.astype(np.float64), targets.astype(np.float64))


def error_px(model: Ridge, features: np.ndarray, targets: np.ndarray) -> float:
    """Mean Euclidean distance (pixels) between predicted and true positions."""
    return float(np.linalg.norm(model.predict(features.astype(np.float64)) - targets, axis=1).mean())
