"""A trained body's scores (docs/method.md, "Body model"), which the body stage logs as body.*: the closed loop
after a prefix and the forward model on held-out motions (tba/model/fidelity.py), each beside
its baseline, and the training error in each feedback mode. The body's key does not hash this
module: it only measures the model the key names."""

from __future__ import annotations

import numpy as np
import torch

from tba.model import fidelity, fit, recognition
from tba.model.mtrnn import MTRNN, forward_model


def scores(cfg, model: MTRNN, train_x: torch.Tensor, held_x: torch.Tensor, cs0: torch.Tensor, feedback: float,
           reader, held_px: np.ndarray) -> tuple[dict[str, float], torch.Tensor]:
    """The scores (unprefixed; the body stage logs them as body.*) on the training (B, T, io) and held-out sequences (their object px (B, T, 2)),
    and the held-out sequences' Cs(0) fitted to them whole (for the recording)."""
    m, s = cfg.mtrnn, model.sizes
    zero = lambda n: torch.zeros(n, s.pb)  # noqa: E731
    full = recognition.recognise(model, held_x, m.recognition_epochs, m.pb_lr, feedback, with_pb=False,
                                 label="recognition (held out)")
    honest, _ = recognition.prefix_scores(model, held_x, m.recognition_epochs, m.pb_lr, feedback,
                                          m.prefix_steps, with_pb=False)
    train = lambda a: fit.mse(model, train_x, cs0, zero(len(train_x)), a)  # noqa: E731 (a: feedback rate)
    return {"heldout_mse": honest,
            **fidelity.baselines(held_x, train_x, m.prefix_steps),
            **fidelity.fidelity(cfg, model, held_x, train_x, cs0, reader, held_px, "fidelity",
                                m.recognition_epochs),
            "heldout_mse.full_fit_open_loop": fit.mse(model, held_x, full.cs0, zero(len(held_x)), 0.0),
            "heldout_mse.full_fit_closed_loop": fit.mse(model, held_x, full.cs0, zero(len(held_x)), 1.0),
            "train_mse": train(feedback), "train_mse.open_loop": train(0.0),
            "train_mse.closed_loop": train(1.0), "train_mse.forward_model": train(forward_model(s))}, full.cs0
