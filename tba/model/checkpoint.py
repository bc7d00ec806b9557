"""Body model checkpoints: weights (the MTRNN's W, b, V, E with mtrnn.cs0_encoder, U with
mtrnn.start_input; a gated cell's own) and per-sequence tensors as a pickle-free archive.

A checkpoint records the sizes it was built for and refuses to load into a model of other
sizes, naming each difference.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import torch
import torch.nn as nn

from tba.artifacts import ArtifactError, load_arrays, save_arrays

FORMAT = "tba.mtrnn"
VERSION = 1


def weights(model: nn.Module) -> tuple[str, ...]:
    """The model's learnt tensors by name (the MTRNN's W, b, V, and E, U where it has them; a
    gated cell's own, tba/model/gated.py), so one format holds whichever cell mtrnn.cell built."""
    return tuple(name for name, _ in model.named_parameters())


def save(path: Path, model: nn.Module, extra: dict[str, np.ndarray], meta: dict) -> Path:
    """Write the model's weights, `extra` arrays (e.g. cs0) and `meta`, atomically."""
    stored = {k: getattr(model, k).detach().cpu().numpy() for k in weights(model)}
    return save_arrays(path, {**stored, **extra},
                       {**meta, "format": FORMAT, "version": VERSION, "sizes": dataclasses.asdict(model.sizes)})


def load(path: Path, model: nn.Module) -> tuple[dict[str, np.ndarray], dict]:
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
