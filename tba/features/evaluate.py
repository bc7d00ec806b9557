"""What a feature extractor keeps of the images, measured on held-out sequences.

- Reconstruction error per tool, beside the error of predicting the training set's mean
  image (a constant output does about that well: anything worth having beats it).
- A linear probe from one frame's features to the object's pixel position, fitted on the
  training sequences, scored on held-out ones, beside the error of always answering the
  object's usual place (its mean training position).
"""

from __future__ import annotations

import numpy as np

from tba.features import extractor as fx
from tba.features import probe


def recon_mse(ex: fx.Extractor, images: np.ndarray) -> float:
    """Mean squared pixel error (pixels in [0, 1]) of the extractor's reconstructions."""
    return float(((fx.reconstruct(ex, images) - images / 255.0) ** 2).mean())


def mean_image_mse(mean: np.ndarray, images: np.ndarray) -> float:
    """The same error for a constant prediction, the mean training image (in [0, 1])."""
    return float(((images / 255.0 - mean) ** 2).mean())


def evaluate(ex: fx.Extractor, data: dict[str, dict], train: dict[str, np.ndarray],
             heldout: dict[str, np.ndarray]) -> dict[str, float]:
    """Metrics of `ex` on babbling arrays `data` (tool -> arrays): `train` (tool -> sequence
    indices) are the trained tools' training sequences, `heldout` every evaluated tool's
    held-out (or, for an unseen tool, all) sequences."""
    m: dict[str, float] = {}
    trained = list(train)
    train_images = np.concatenate([data[t]["images"][train[t]] for t in trained])
    mean = (train_images / 255.0).mean(axis=(0, 1))  # (H, W) the mean training image
    flat = lambda t, s, k: data[t][k][s].reshape(-1, *data[t][k].shape[2:])  # noqa: E731  (frames, ...)
    train_feats = np.concatenate([fx.extract(ex, flat(t, train[t], "images")) for t in trained])
    train_px = np.concatenate([flat(t, train[t], "object_px") for t in trained])
    usual = train_px.mean(0)  # the object's usual place: the baseline of the position probe
    m["features.recon_mse.train"] = float(np.mean([recon_mse(ex, data[t]["images"][train[t]]) for t in trained]))
    w = probe.fit(train_feats, train_px)
    m["features.object_pos_error_px.train"] = probe.error_px(w, train_feats, train_px)
    for t, seq in heldout.items():
        images = data[t]["images"][seq]
        m[f"features.recon_mse.{t}"] = recon_mse(ex, images)
        m[f"features.mean_image_mse.{t}"] = mean_image_mse(mean, images)
        feats = fx.extract(ex, flat(t, seq, "images"))
        px = flat(t, seq, "object_px")
        m[f"features.object_pos_error_px.{t}"] = probe.error_px(w, feats, px)
        m[f"features.object_pos_usual_place_px.{t}"] = float(np.linalg.norm(px - usual, axis=1).mean())
    for name, tools in (("heldout", [t for t in heldout if t in trained]),
                        ("unseen", [t for t in heldout if t not in trained])):
        if tools:
            for metric in ("recon_mse", "mean_image_mse", "object_pos_error_px", "object_pos_usual_place_px"):
                m[f"features.{metric}.{name}"] = float(np.mean([m[f"features.{metric}.{t}"] for t in tools]))
    m["features.object_pos_error_px"] = m["features.object_pos_error_px.heldout"]
    # the headline: held-out error as a share of the mean image's (1 = no better than a constant)
    m["features.recon_vs_mean"] = m["features.recon_mse.heldout"] / m["features.mean_image_mse.heldout"]
    return m
