"""A Gaussian-process outcome model over the babbling family's motions (beyond the paper;
docs/method.md, "How densely babbling covers the motions").

Where the object ends, in the image, from the six numbers that make a babbled motion (its
via-poses) and the object's start on the desk:

    d = f(v, s) + e,    f ~ GP(0, c^2 k(., .)),    e ~ N(0, sigma_n^2)
    k(x, x') = exp(-1/2 sum_i (x_i - x'_i)^2 / l_i^2)       (an RBF length scale per input)

v the via-poses (P x J rad), s the object start (in the joints' scale: START_SCALE, PX_SCALE),
d the object's displacement (px); with a tool's PB as a further input, one model serves several
tools. Why a GP: the outcome is smooth in the motion (about 15 px per
radian, measured), and 150 motions cover six dimensions at 0.26 rad, too sparsely for recall;
a smooth interpolant with a length scale per input is what such data support. c, l, sigma_n
are fitted by maximum marginal likelihood (scikit-learn), one model per initial pose.
"""

from __future__ import annotations

import warnings
from typing import Optional

import numpy as np
from sklearn.exceptions import ConvergenceWarning
from sklearn.gaussian_process import GaussianProcessRegressor
from sklearn.gaussian_process.kernels import RBF, ConstantKernel, WhiteKernel

# the object's start into the joints' scale (it spreads over a few cm, a few px): metres x 10;
# pixels x 0.27 (about 2.7 cm per px on the desk camera, so the same scale). Only where the
# fit starts depends on it: each input's length scale is fitted.
START_SCALE = 10.0
PX_SCALE = 0.27


def inputs(via: np.ndarray, start: np.ndarray, context: Optional[np.ndarray] = None) -> np.ndarray:
    """via (N, P, J) rad, start (N, 2) the object's start in the joints' scale, context (N, C)
    anything else the outcome depends on (a tool's PB) -> (N, P*J + 2 [+ C])."""
    parts = [via.reshape(len(via), -1), start] + ([context] if context is not None else [])
    return np.concatenate(parts, 1)


def fit(via: np.ndarray, start: np.ndarray, displacement_px: np.ndarray, seed: int = 0,
        context: Optional[np.ndarray] = None) -> GaussianProcessRegressor:
    """The model of N recorded motions from one initial pose: via (N, P, J), start (N, 2),
    displacement_px (N, 2) the object's final minus start position in the image."""
    x = inputs(via, start, context)
    kernel = ConstantKernel(1.0) * RBF(length_scale=np.full(x.shape[1], 0.5)) + WhiteKernel(0.5)
    gp = GaussianProcessRegressor(kernel, normalize_y=True, n_restarts_optimizer=1, random_state=seed)
    with warnings.catch_warnings():
        # a length scale at its upper bound is an input the outcome does not depend on, a noise
        # level at its lower bound an exact fit: what the fit should find, not a failure
        warnings.simplefilter("ignore", ConvergenceWarning)
        return gp.fit(x, displacement_px)


def predict(model: GaussianProcessRegressor, via: np.ndarray, start: np.ndarray,
            context: Optional[np.ndarray] = None) -> np.ndarray:
    """(N, 2) the predicted displacement (px) of N motions via (N, P, J) from object starts (N, 2)."""
    return model.predict(inputs(via, start, context))


def best(model: GaussianProcessRegressor, via: np.ndarray, start: np.ndarray, target_px: np.ndarray,
         context: Optional[np.ndarray] = None, std_weight: float = 0.0) -> tuple[int, np.ndarray, float]:
    """Of N candidate motions via (N, P, J) from one object start (N, 2), the one whose predicted
    displacement lands nearest target_px (2,) (the goal's displacement from the start):

        argmin_n |mu_n - target|^2 + w (s_u,n^2 + s_v,n^2)

    mu_n, s_n the GP's posterior mean and standard deviation; w = std_weight (1: the expected
    squared miss under the posterior, which prefers motions the model knows). Returns (n, mu_n (2,),
    its squared miss |mu_n - target|^2)."""
    x = inputs(via, start, context)
    if std_weight:
        mu, sd = model.predict(x, return_std=True)  # (N, 2), (N, 2)
        score = ((mu - target_px) ** 2).sum(1) + std_weight * (sd ** 2).sum(1)
    else:
        mu = model.predict(x)
        score = ((mu - target_px) ** 2).sum(1)
    n = int(score.argmin())
    return n, mu[n], float(((mu[n] - target_px) ** 2).sum())
