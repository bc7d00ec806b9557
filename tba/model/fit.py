"""BPTT for the MTRNN's phases: one loop, told which tensors it may change.

body:         W, b and each sequence's Cs(0), on bare-hand sequences (PB inert)
tools:        PB weights V, each sequence's PB (and Cs(0) with mtrnn.tools_cs0=learn); W, b frozen
recognition:  each sequence's PB and/or Cs(0); every weight frozen (tba.model.recognition)
"""

from __future__ import annotations

import time
from contextlib import closing, contextmanager
from typing import Callable, Iterator, Optional

import torch

from tba import progress
from tba.model.mtrnn import MTRNN, prediction_loss


@contextmanager
def only_training(model: MTRNN, train: list[torch.Tensor]) -> Iterator[None]:
    """Within: gradients reach the tensors in `train` and no other model parameter; after,
    every flag is as it was (a plain tensor in `train` stops requiring gradients)."""
    frozen = [p for p in model.parameters() if not any(p is t for t in train)]
    saved = [p.requires_grad for p in frozen]
    for p in frozen:
        p.requires_grad_(False)
    for t in train:
        t.requires_grad_(True)
    try:
        yield
    finally:
        for p, flag in zip(frozen, saved):
            p.requires_grad_(flag)
        for t in train:
            if not isinstance(t, torch.nn.Parameter):
                t.requires_grad_(False)


def fit(model: MTRNN, teacher: torch.Tensor, cs0: torch.Tensor, pb: torch.Tensor, train: list[torch.Tensor],
        feedback: float, epochs: int, lr: float, report: Optional[Callable[[dict], None]] = None,
        report_every: int = 50, steps: Optional[int] = None, label: str = "BPTT",
        cs0_index: Optional[torch.Tensor] = None) -> list[dict]:
    """Adam on the tensors in `train` (full batch), minimising the prediction error of the
    first `steps` predictions (default: all T - 1).

    teacher (B, T, io); pb (B, pb) and cs0 (B, slow), or with `cs0_index` (B,) cs0 (M, slow)
    shared by the rows that index the same entry, are updated in place when listed.
    Returns the learning curve [{step, seconds, loss}].
    """
    opt = torch.optim.Adam(train, lr=lr)
    curve, start = [], time.perf_counter()
    bar = progress.bar(epochs, label, unit="epoch")
    with only_training(model, train), closing(bar):
        for epoch in range(1, epochs + 1):
            opt.zero_grad(set_to_none=True)
            rows_cs0 = cs0 if cs0_index is None else cs0[cs0_index]  # (B, slow)
            loss = prediction_loss(model(teacher, rows_cs0, pb, feedback, steps), teacher)
            loss.backward()
            opt.step()
            bar.update()
            if epoch % report_every == 0 or epoch == epochs:
                row = {"step": epoch, "seconds": time.perf_counter() - start, "loss": loss.item()}
                curve.append(row)
                bar.set_postfix(loss=f"{row['loss']:.5f}")
                if report:
                    report(row)
    return curve


def mse(model: MTRNN, teacher: torch.Tensor, cs0: torch.Tensor, pb: torch.Tensor, feedback: float,
        start: int = 0) -> float:
    """Prediction MSE of the whole sequence, counting predictions from step `start` on."""
    with torch.no_grad():
        return prediction_loss(model(teacher, cs0, pb, feedback), teacher, start).item()
