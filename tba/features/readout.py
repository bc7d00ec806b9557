"""The pixel readout: where the object is, read off one frame's image features.

One readout per extractor, fitted on the features' training frames only (the trained tools'
training sequences of the one split) and then used for every prediction the evaluation puts
into pixels: the goal image's features, the model's predicted final features, the executed
final frame's. So each link of the chain (features, model, plan) is scored in the task's own
unit, by the same map. A small MLP (two hidden layers of 256, early stopping on a tenth of
the frames): the object's position is a nonlinear function of the features. Measured on the
paper-scale DNN features' held-out final frames of the trained tools, median error px: this
MLP 1.8 / 2.9 / 4.4 (bare / I / T), one hidden layer of 128 2.0 / 4.1 / 5.3, 5 nearest
neighbours 3.3 / 5.9 / 5.1 (neighbours find frames of a similar arm pose, not object place),
the usual place 3.1 / 5.2 / 5.2 (docs/method.md, "Evaluation").
"""

from __future__ import annotations

import numpy as np
from sklearn.compose import TransformedTargetRegressor
from sklearn.neural_network import MLPRegressor
from sklearn.pipeline import Pipeline, make_pipeline
from sklearn.preprocessing import StandardScaler

from tba.features import extractor as fx
from tba.features.train import split

HIDDEN = (256, 256)  # (assumed; measured against smaller nets and neighbours, above)


def fit(features: np.ndarray, px: np.ndarray, seed: int = 0) -> Pipeline:
    """features (N, F) of training frames, their object pixels (N, 2) -> the readout. Inputs and
    targets standardised (pixel positions are tens of units, far from the net's init scale)."""
    net = MLPRegressor(hidden_layer_sizes=HIDDEN, max_iter=300, early_stopping=len(features) >= 50,
                       random_state=seed)
    model = make_pipeline(StandardScaler(), TransformedTargetRegressor(net, transformer=StandardScaler()))
    return model.fit(features.astype(np.float64), px.astype(np.float64))


def predict(readout: Pipeline, features: np.ndarray) -> np.ndarray:
    """features (..., F) -> object pixels (..., 2)."""
    f = np.asarray(features, np.float64)
    return readout.predict(f.reshape(-1, f.shape[-1])).reshape(*f.shape[:-1], 2)


def from_training_frames(ex: fx.Extractor, data: dict, train: dict) -> tuple[Pipeline, np.ndarray]:
    """(the readout fitted on every frame of the training sequences `train` (tool -> indices)
    of the babbling arrays `data` (tool -> arrays), the object's usual place (2,) on them: the
    trivial answer a readout must beat)."""
    feats = np.concatenate([fx.extract(ex, data[t]["images"][s]).reshape(-1, ex.n_features) for t, s in train.items()])
    px = np.concatenate([data[t]["object_px"][s].reshape(-1, 2) for t, s in train.items()])
    return fit(feats, px), px.mean(0)


def for_extractor(cfg, ex: fx.Extractor, data: dict) -> tuple[Pipeline, np.ndarray]:
    """(the readout of extractor `ex`, the object's usual place), fitted on the frames `ex`
    trained on: the trained tools' training sequences of `data` (tool -> babbling arrays)."""
    return from_training_frames(ex, data, split(cfg, data)[0])
