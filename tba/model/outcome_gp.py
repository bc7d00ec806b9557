"""A Gaussian-process outcome model over the babbling family's motions (beyond the paper;
docs/method.md, "How densely babbling covers the motions").

Where the object ends, in the image, from the six numbers that make a babbled motion (its
via-poses) and the object's start on the desk:

    d = f(v, s) + e,    f ~ GP(0, c^2 k(., .)),    e ~ N(0, sigma_n^2)
    k(x, x') = exp(-1/2 sum_i (x_i - x'_i)^2 / l_i^2)       (an RBF length scale per input)

v the via-poses (P x J rad), s the object start (m, times 10 so that its scale is the joints'),
d the object's displacement (px). Why a GP: the outcome is smooth in the motion (about 15 px per
radian, measured), and 150 motions cover six dimensions at 0.26 rad, too sparsely for recall;
a smooth interpolant with a length scale per input is what such data support. c, l, sigma_n
are fitted by maximum marginal likelihood (scikit-learn), one model per initial pose.
"""

from __future__ import annotations

import warnings

import numpy as np
from sklearn.exceptions import ConvergenceWarning
from sklearn.gaussian_process import GaussianProcessRegressor
from sklearn.gaussian_process.kernels import RBF, ConstantKernel, WhiteKernel

START_SCALE = 10.0  # metres -> the joints' scale: the object start spreads over a few cm


def inputs(via: np.ndarray, object_xy: np.ndarray) -> np.ndarray:
    """via (N, P, J) rad, object_xy (N, 2) m -> (N, P*J + 2)."""
    return np.concatenate([via.reshape(len(via), -1), START_SCALE * object_xy], 1)


def fit(via: np.ndarray, object_xy: np.ndarray, displacement_px: np.ndarray, seed: int = 0) -> GaussianProcessRegressor:
    """The model of N recorded motions from one initial pose: via (N, P, J), object_xy (N, 2),
    displacement_px (N, 2) the object's final minus start position in the image."""
    x = inputs(via, object_xy)
    kernel = ConstantKernel(1.0) * RBF(length_scale=np.full(x.shape[1], 0.5)) + WhiteKernel(0.5)
    gp = GaussianProcessRegressor(kernel, normalize_y=True, n_restarts_optimizer=1, random_state=seed)
    with warnings.catch_warnings():
        # a length scale at its upper bound is an input the outcome does not depend on, a noise
        # level at its lower bound an exact fit: what the fit should find, not a failure
        warnings.simplefilter("ignore", ConvergenceWarning)
        return gp.fit(x, displacement_px)


def predict(model: GaussianProcessRegressor, via: np.ndarray, object_xy: np.ndarray) -> np.ndarray:
    """(N, 2) the predicted displacement (px) of N motions via (N, P, J) from object starts (N, 2)."""
    return model.predict(inputs(via, object_xy))
