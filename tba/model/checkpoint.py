"""MTRNN checkpoints: weights (W, b, V, E with mtrnn.cs0_encoder, U with mtrnn.start_input) and per-sequence
tensors as a pickle-free archive.

A checkpoint records the sizes it was built for and refuses to load into a model of other
sizes, naming each difference.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import torch

from tba.artifacts import ArtifactError, load_arrays, save_arrays
from tba.model.mtrnn import MTRNN

FORMAT = "tba.mtrnn"
VERSION = 1
WEIGHTS = ("W", "b", "V")


def weights(model: MTRNN) -> tuple[str, ...]:
    return WEIGHTS + tuple(k for k in ("E", "U") if getattr(model, k) is not None)


def save(path: Path, model: MTRNN, extra: dict[str, np.ndarray], meta: dict) -> Path:
    """Write the model's weights, `extra` arrays (e.g. cs0) and `meta`, atomically."""
    stored = {k: getattr(model, k).detach().cpu().numpy() for k in weights(model)}
    return save_arrays(path, {**stored, **extra},
                       {**meta, "format": FORMAT, "version": VERSION, "sizes": dataclasses.asdict(model.sizes)})


def load(path: Path, model: MTRNN) -> tuple[dict[str, np.ndarray], dict]:
    """Copy the stored weights into `model`; return the other arrays and the meta."""
    arrays, meta = load_arrays(path, what="MTRNN checkpoint")
    if meta.get("format") != FORMAT or meta.get("version") != VERSION:
        raise ArtifactError(f"{path} is not an MTRNN checkpoint of version {VERSION} "
                            f"(format {meta.get('format')!r}, version {meta.get('version')!r})")
    want, stored = dataclasses.asdict(model.sizes), meta["sizes"]
    # a size added since the checkpoint was written has its default there
    stored = {f.name: stored.get(f.name, f.default) for f in dataclasses.fields(model.sizes)}
    diff = {k: (stored.get(k), v) for k, v in want.items() if stored.get(k) != v}
    if diff:
        text = ", ".join(f"{k}: checkpoint {a}, config {b}" for k, (a, b) in diff.items())
        raise ArtifactError(f"MTRNN checkpoint {path} was built for other sizes ({text}): retrain it "
                            f"(tba stage=body) or set mtrnn.* to the checkpoint's sizes")
    with torch.no_grad():
        for k in weights(model):
            getattr(model, k).copy_(torch.from_numpy(arrays.pop(k)))
    return arrays, meta
