"""A learned outcome model: the final frame's image features a motion leads to, from the start
frame's features, the motion's joints and the tool's PB (beyond the paper; docs/method.md,
"Methods").

Not recurrent: one regression from the whole motion to where it ends, so it cannot drift
step by step where nothing touches the object, and no Cs(0) can store a sequence's outcome.
Extremely randomised trees (scikit-learn's ExtraTreesRegressor) on the change of the features,
f_T = f_0 + g(q_1..T, f_0, PB): trees fit the few hundred sequences PB is trained on without
tuning a net, and a change of zero (the object stays) is what they return where no training
motion moved it. It learns from image features only, like the MTRNN: object positions are
the evaluation's, never an input. On seed 1's fig17 goals (spatial features, paper scale;
docs/method.md, "Evaluation") it puts the goal episodes' final object at 5.0 px median through
the pixel readout, against 8.3 px for the MTRNN's forward model and 7.95 px for "it stays".
"""

from __future__ import annotations

import numpy as np
from sklearn.ensemble import ExtraTreesRegressor


def inputs(joints: np.ndarray, start_features: np.ndarray, pb: np.ndarray) -> np.ndarray:
    """joints (N, T, J) normalised, start_features (N, F), pb (N, P) -> (N, T*J + F + P)."""
    return np.concatenate([joints.reshape(len(joints), -1), start_features, pb], 1).astype(np.float32)


def fit(joints: np.ndarray, start_features: np.ndarray, pb: np.ndarray, final_features: np.ndarray,
        trees: int, seed: int) -> ExtraTreesRegressor:
    """The outcome model of N training sequences: joints (N, T, J) normalised, their first and
    last frames' features (N, F) and the PB each was fitted with (N, P)."""
    model = ExtraTreesRegressor(n_estimators=trees, min_samples_leaf=1, random_state=seed, n_jobs=1)
    return model.fit(inputs(joints, start_features, pb), final_features - start_features)  # target: f_T - f_0


def predict(model: ExtraTreesRegressor, joints: np.ndarray, start_features: np.ndarray, pb: np.ndarray) -> np.ndarray:
    """(N, F) the final features of N motions: f_T = f_0 + g(q, f_0, PB)."""
    return start_features + model.predict(inputs(joints, start_features, pb))
