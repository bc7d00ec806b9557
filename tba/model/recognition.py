"""Recognition (the paper's phase 3): fit a sequence's Cs(0) and PB with every weight fixed.

Used for unseen tools, for held-out sequences, and, on a prefix of a sequence, for the
honest held-out score: recognise from the first k steps, then predict the rest closed loop
(feedback 1, as generation runs), which is what planning from a goal needs the model to do.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Optional

import torch

from tba.model import fit
from tba.model.mtrnn import MTRNN


@dataclass
class Recognised:
    cs0: torch.Tensor  # (B, slow)
    pb: torch.Tensor  # (B, pb)
    curve: list[dict]


def recognise(model: MTRNN, data: torch.Tensor, epochs: int, lr: float, feedback: float, *,
              with_pb: bool = True, cs0: Optional[torch.Tensor] = None, pb: Optional[torch.Tensor] = None,
              motions: Optional[torch.Tensor] = None, prefix: Optional[int] = None,
              label: str = "recognition") -> Recognised:
    """Fit each sequence's PB and Cs(0) of data (B, T, io) to its first `prefix` predictions
    (default: all), every weight fixed.

    A given `cs0` (B, slow) or `pb` (B, pb) stays fixed (with_pb=False also keeps PB at zero);
    `motions` (B,) ints make the sequences with the same value share one Cs(0)."""
    s = model.sizes
    fixed_cs0, fixed_pb = cs0 is not None, pb is not None or not with_pb
    if motions is not None and not fixed_cs0:
        ids, index = torch.unique(motions, return_inverse=True)
        table = data.new_zeros(len(ids), s.slow)  # one Cs(0) per motion
    else:
        index, table = None, cs0.clone().to(data) if fixed_cs0 else data.new_zeros(len(data), s.slow)
    pb = pb.clone().to(data) if pb is not None else data.new_zeros(len(data), s.pb)
    train = ([] if fixed_cs0 else [table]) + ([] if fixed_pb else [pb])
    curve = fit.fit(model, data, table, pb, train, feedback, epochs, lr, steps=prefix, label=label,
                    cs0_index=index) if train else []
    rows = table if index is None else table[index]
    return Recognised(rows.detach(), pb.detach(), curve)


def prefix_scores(model: MTRNN, data: torch.Tensor, epochs: int, lr: float, feedback: float, prefix: int,
                  **kw) -> tuple[float, Recognised]:
    """(closed-loop MSE of the steps after the prefix, what was recognised from the prefix).

    Predictions 0..prefix-1 (of teacher frames 1..prefix) fit Cs(0)/PB (keywords as for
    recognise); the score counts the closed-loop predictions of frames prefix+1 .. T-1,
    which recognition never saw."""
    r = recognise(model, data, epochs, lr, feedback, prefix=prefix, label="recognition (prefix)", **kw)
    return fit.mse(model, data, r.cs0, r.pb, 1.0, start=prefix), r
