"""What a feature extractor keeps of the images, measured on held-out sequences.

Each measure stands beside the trivial answer it must beat:
- reconstruction error per tool, beside predicting the training set's mean image (a constant
  output does about that well);
- the object's pixel position read off one frame's features by a linear probe, beside
  always answering the object's usual (mean) place; and, on frames where the object has
  moved (>= 1 px from where its sequence started), by a small MLP probe (one hidden layer of
  128 units; the linear one beside it), beside "it is where it started";
- the tool's identity read off one frame's features by the same MLP probe (and a linear,
  logistic-regression one), among the trained tools and among all tools, beside a probe on
  the frame's mean brightness and beside chance.
Probes are fitted on training sequences and scored on held-out ones.
"""

from __future__ import annotations

import numpy as np
from sklearn.compose import TransformedTargetRegressor
from sklearn.linear_model import LogisticRegression
from sklearn.neural_network import MLPClassifier, MLPRegressor
from sklearn.pipeline import make_pipeline
from sklearn.preprocessing import StandardScaler

from tba.features import extractor as fx
from tba.features import probe

MOVED_PX = 1.0  # a frame's object has "moved" once this far from its sequence's start


def recon_mse(ex: fx.Extractor, images: np.ndarray) -> float:
    """Mean squared pixel error (pixels in [0, 1]) of the extractor's reconstructions."""
    return float(((fx.reconstruct(ex, images) - images / 255.0) ** 2).mean())


def mean_image_mse(mean: np.ndarray, images: np.ndarray) -> float:
    """The same error for a constant prediction, the mean training image (in [0, 1])."""
    return float(((images / 255.0 - mean) ** 2).mean())


def mlp(kind: str):
    """The nonlinear probe: one hidden layer of 128 units, early stopping, inputs (and a
    regressor's targets: pixel positions are tens of units, far from the net's init scale)
    standardised."""
    net = (MLPClassifier if kind == "classifier" else MLPRegressor)(
        hidden_layer_sizes=(128,), max_iter=300, early_stopping=True, random_state=0)
    if kind != "classifier":
        net = TransformedTargetRegressor(net, transformer=StandardScaler())
    return make_pipeline(StandardScaler(), net)


def classify(train_x: np.ndarray, train_y: np.ndarray, test_x: np.ndarray, test_y: np.ndarray,
             nonlinear: bool = False) -> float:
    """Held-out accuracy of a logistic-regression (or MLP) probe, inputs standardised."""
    model = mlp("classifier") if nonlinear else make_pipeline(StandardScaler(), LogisticRegression(max_iter=2000))
    return float(model.fit(train_x, train_y).score(test_x, test_y))


def moved_frames(arrays: dict, seqs: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(sequence, step) of the frames of `seqs` whose object is >= MOVED_PX from its start,
    and those frames' object pixels (n, 2) and start pixels (n, 2)."""
    px = arrays["object_px"][seqs]  # (S, T, 2)
    moved = np.linalg.norm(px - px[:, :1], axis=-1) >= MOVED_PX  # (S, T)
    s, t = np.nonzero(moved)
    return np.stack([seqs[s], t], 1), px[s, t], px[s, 0]


def evaluate(ex: fx.Extractor, data: dict[str, dict], train: dict[str, np.ndarray],
             heldout: dict[str, np.ndarray], id_split: dict[str, tuple]) -> dict[str, float]:
    """Metrics of `ex` on babbling arrays `data` (tool -> arrays). `train`: the trained tools'
    training sequences; `heldout`: every evaluated tool's held-out sequences (all of an
    unseen tool's); `id_split`: tool -> (sequences the tool-identity probe fits on, those it
    is scored on), for every tool."""
    m: dict[str, float] = {}
    trained = list(train)
    frames = lambda t, s, k="images": data[t][k][s].reshape(-1, *data[t][k].shape[2:])  # noqa: E731
    feats = {t: fx.extract(ex, data[t]["images"]) for t in data}  # (N, T, F) per tool
    flat_feats = lambda t, s: feats[t][s].reshape(-1, ex.n_features)  # noqa: E731

    train_images = np.concatenate([frames(t, train[t]) for t in trained])
    mean = (train_images / 255.0).mean(axis=0)  # (H, W) the mean training image
    train_px = np.concatenate([frames(t, train[t], "object_px") for t in trained])
    usual = train_px.mean(0)  # the object's usual place
    train_f = np.concatenate([flat_feats(t, train[t]) for t in trained])
    m["features.recon_mse.train"] = float(np.mean([recon_mse(ex, data[t]["images"][train[t]]) for t in trained]))
    w = probe.fit(train_f, train_px)
    m["features.object_pos_error_px.train"] = probe.error_px(w, train_f, train_px)
    nonlinear = mlp("regressor").fit(train_f, train_px)
    for t, seq in heldout.items():
        images = data[t]["images"][seq]
        px = frames(t, seq, "object_px")
        m[f"features.recon_mse.{t}"] = recon_mse(ex, images)
        m[f"features.mean_image_mse.{t}"] = mean_image_mse(mean, images)
        m[f"features.object_pos_error_px.{t}"] = probe.error_px(w, flat_feats(t, seq), px)
        m[f"features.object_pos_usual_place_px.{t}"] = float(np.linalg.norm(px - usual, axis=1).mean())
        idx, moved_px, start_px = moved_frames(data[t], seq)
        if len(idx):
            f = feats[t][idx[:, 0], idx[:, 1]]
            m[f"features.moved_object_error_px.{t}"] = float(np.linalg.norm(nonlinear.predict(f) - moved_px, axis=1).mean())
            m[f"features.moved_object_linear_error_px.{t}"] = probe.error_px(w, f, moved_px)
            m[f"features.moved_object_start_px.{t}"] = float(np.linalg.norm(moved_px - start_px, axis=1).mean())
    for name, tools in (("heldout", [t for t in heldout if t in trained]),
                        ("unseen", [t for t in heldout if t not in trained])):
        for metric in ("recon_mse", "mean_image_mse", "object_pos_error_px", "object_pos_usual_place_px",
                       "moved_object_error_px", "moved_object_linear_error_px", "moved_object_start_px"):
            values = [m[f"features.{metric}.{t}"] for t in tools if f"features.{metric}.{t}" in m]
            if values:
                m[f"features.{metric}.{name}"] = float(np.mean(values))
    m["features.object_pos_error_px"] = m["features.object_pos_error_px.heldout"]
    # the headlines: held-out error as a share of the mean image's (1 = no better than a
    # constant), and of the moved object's start (1 = no better than "it did not move")
    m["features.recon_vs_mean"] = m["features.recon_mse.heldout"] / m["features.mean_image_mse.heldout"]
    if "features.moved_object_start_px.heldout" in m:
        m["features.moved_object_vs_start"] = (m["features.moved_object_error_px.heldout"]
                                               / m["features.moved_object_start_px.heldout"])
    m.update(tool_identity(feats, data, trained, id_split))
    return m


def tool_identity(feats: dict, data: dict, trained: list[str], id_split: dict[str, tuple]) -> dict[str, float]:
    """Which tool is in the hand, read off one frame: by its features, and by its mean
    brightness alone (which must not tell: tools share one gray level)."""
    m = {}
    for name, tools in (("trained", trained), ("all", list(id_split))):
        if len(tools) < 2 or (name == "all" and tools == trained):
            continue
        split = {}
        for part in (0, 1):
            seqs = {t: id_split[t][part] for t in tools}
            x = np.concatenate([feats[t][seqs[t]].reshape(-1, feats[t].shape[-1]) for t in tools])
            b = np.concatenate([data[t]["images"][seqs[t]].reshape(len(seqs[t]) * data[t]["images"].shape[1], -1)
                                .mean(1, keepdims=True) / 255.0 for t in tools])
            y = np.concatenate([[t] * (len(seqs[t]) * feats[t].shape[1]) for t in tools])
            split[part] = (x, b, y)
        (fx_, fb, fy), (tx, tb, ty) = split[0], split[1]
        m[f"features.tool_id_accuracy.{name}"] = classify(fx_, fy, tx, ty, nonlinear=True)
        m[f"features.tool_id_linear_accuracy.{name}"] = classify(fx_, fy, tx, ty)
        m[f"features.tool_id_brightness_accuracy.{name}"] = classify(fb, fy, tb, ty)
        m[f"features.tool_id_chance.{name}"] = 1.0 / len(tools)
    return m
