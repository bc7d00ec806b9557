"""Rerun views of an MTRNN: its predictions beside the sequences they predict."""

from __future__ import annotations

from pathlib import Path
from typing import Callable, Optional

import rerun as rr
import torch

from tba import figures
from tba.features import extractor as fx
from tba.recording import close_recording, open_recording


def predictions(path: Path, model, ex, data: torch.Tensor, cs0: torch.Tensor, n: int, run_id: str,
                pb: Optional[torch.Tensor] = None, name: str = "body") -> Path:
    """An MTRNN's predictions of teacher sequences `data` (B, T, io) against the sequences:
    decoded images and joints, open loop (feedback 0) and closed loop (feedback 1)."""
    F = ex.n_features
    pb = torch.zeros(len(data), model.sizes.pb) if pb is None else pb
    with torch.no_grad():
        preds = {"open_loop": model(data[:n], cs0[:n], pb[:n], 0.0), "closed_loop": model(data[:n], cs0[:n], pb[:n], 1.0)}
    rec = open_recording(path, run_id, name)
    try:
        for i in range(min(n, len(data))):
            actual = fx.decode(ex, data[i, :, :F].numpy())
            decoded = {k: fx.decode(ex, v[i, :, :F].numpy()) for k, v in preds.items()}
            for t in range(data.shape[1] - 1):
                rec.set_time("frame", sequence=i * data.shape[1] + t + 1)
                rec.log("actual/image", rr.Image(figures.to_uint8(actual[t + 1])))
                for k in preds:
                    rec.log(f"{k}/image", rr.Image(figures.to_uint8(decoded[k][t])))
                for j in range(data.shape[2] - F):
                    rec.log(f"joints/{j}/actual", rr.Scalars(float(data[i, t + 1, F + j])))
                    for k, v in preds.items():
                        rec.log(f"joints/{j}/{k}", rr.Scalars(float(v[i, t, F + j])))
    finally:
        close_recording(rec)
    return path


def body_fit(output: Callable[[str, str], Path], fit, ex, n: int, run_id: str) -> None:
    """A fitted body's (model/body_training.py BodyFit) learning curve and a recording of its
    first n held-out predictions, written through output(folder, name)."""
    figures.learning_curve(output("figures", "body_learning_curve.png"),
                           [([r["step"] for r in fit.curve], [r["loss"] for r in fit.curve], "epoch")],
                           "training prediction MSE")
    predictions(output("recordings", "body.rrd"), fit.model, ex, fit.held_x, fit.held_cs0, n, run_id)
