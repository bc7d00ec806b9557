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
from tba.model.mtrnn import MTRNN, forward_model, group_rates


@dataclass
class Recognised:
    cs0: torch.Tensor  # (B, slow)
    pb: torch.Tensor  # (B, pb)
    curve: list[dict]


def recognise(model: MTRNN, data: torch.Tensor, epochs: int, lr: float, feedback: float | torch.Tensor, *,
              with_pb: bool = True, cs0: Optional[torch.Tensor] = None, pb: Optional[torch.Tensor] = None,
              motions: Optional[torch.Tensor] = None, prefix: Optional[int] = None,
              weights: Optional[torch.Tensor] = None, label: str = "recognition") -> Recognised:
    """Fit each sequence's PB and Cs(0) of data (B, T, io) to its first `prefix` predictions
    (default: all), every weight fixed, the IO units' errors weighted by `weights` (io,).

    A given `cs0` (B, slow) or `pb` (B, pb) stays fixed (with_pb=False also keeps PB at zero);
    `motions` (B,) ints make the sequences with the same value share one Cs(0)."""
    s = model.sizes
    if s.ignores_cs0 and cs0 is None:  # the model ignores Cs(0): there is none to recognise
        cs0 = data.new_zeros(len(data), s.slow)
    fixed_cs0, fixed_pb = cs0 is not None, pb is not None or not with_pb
    if motions is not None and not fixed_cs0:
        ids, index = torch.unique(motions, return_inverse=True)
        table = data.new_zeros(len(ids), s.slow)  # one Cs(0) per motion
    else:
        index, table = None, cs0.clone().to(data) if fixed_cs0 else data.new_zeros(len(data), s.slow)
    pb = pb.clone().to(data) if pb is not None else data.new_zeros(len(data), s.pb)
    train = ([] if fixed_cs0 else [table]) + ([] if fixed_pb else [pb])
    curve = fit.fit(model, data, table, pb, train, feedback, fit.Schedule(epochs, lr, steps=prefix, weights=weights),
                    cs0_index=index, label=label) if train else []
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


def from_motion(model: MTRNN, data: torch.Tensor, epochs: int, lr: float, pb: Optional[torch.Tensor] = None,
                label: str = "recognition (joints)") -> Recognised:
    """Cs(0) recognised from the joints alone, the model run as a forward model (features
    closed loop, joints read from the motion): what a planner that knows the motion, and not
    its outcome, can know. PB stays as given (zero by default)."""
    s = model.sizes
    return recognise(model, data, epochs, lr, forward_model(s), pb=pb if pb is not None else data.new_zeros(len(data), s.pb),
                     weights=group_rates(s, 0.0, 1.0), label=label)


def forward_errors(model: MTRNN, data: torch.Tensor, cs0: torch.Tensor, pb: torch.Tensor) -> dict[str, float]:
    """The forward model's feature error on data (B, T, io), joints given and features closed
    loop: {all: mean over every predicted step, final: the last step only}."""
    F = model.sizes.features
    with torch.no_grad():
        pred = model(data, cs0, pb, forward_model(model.sizes))[..., :F]  # (B, T - 1, F)
    err = (pred - data[:, 1:, :F]) ** 2
    return {"all": err.mean().item(), "final": err[:, -1].mean().item()}
