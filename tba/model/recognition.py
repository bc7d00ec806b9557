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
              with_pb: bool = True, cs0: Optional[torch.Tensor] = None, prefix: Optional[int] = None,
              label: str = "recognition") -> Recognised:
    """Fit PB (if `with_pb`) and Cs(0) (unless `cs0` is given, which then stays fixed) of each
    sequence of data (B, T, io) to its first `prefix` predictions (default: all)."""
    s = model.sizes
    fixed_cs0 = cs0 is not None
    cs0 = cs0.clone().to(data) if fixed_cs0 else data.new_zeros(len(data), s.slow)
    pb = data.new_zeros(len(data), s.pb)
    train = ([] if fixed_cs0 else [cs0]) + ([pb] if with_pb else [])
    curve = fit.fit(model, data, cs0, pb, train, feedback, epochs, lr, steps=prefix, label=label) if train else []
    return Recognised(cs0.detach(), pb.detach(), curve)


def prefix_scores(model: MTRNN, data: torch.Tensor, epochs: int, lr: float, feedback: float, prefix: int, *,
                  with_pb: bool = True, cs0: Optional[torch.Tensor] = None) -> tuple[float, Recognised]:
    """(closed-loop MSE of the steps after the prefix, what was recognised from the prefix).

    Predictions 0..prefix-1 (of teacher frames 1..prefix) fit Cs(0)/PB; the score counts the
    closed-loop predictions of frames prefix+1 .. T-1, which recognition never saw."""
    r = recognise(model, data, epochs, lr, feedback, with_pb=with_pb, cs0=cs0, prefix=prefix,
                  label="recognition (prefix)")
    return fit.mse(model, data, r.cs0, r.pb, 1.0, start=prefix), r
