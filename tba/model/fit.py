"""BPTT for the MTRNN's phases: one loop, told which tensors it may change.

body:         W, b and each sequence's Cs(0), on bare-hand sequences (PB inert)
tools:        PB weights V, each sequence's PB (and Cs(0) with mtrnn.tools_cs0=learn); W, b frozen
recognition:  each sequence's PB and/or Cs(0); every weight frozen (tba.model.recognition)
"""

from __future__ import annotations

import time
from contextlib import closing, contextmanager
from contextvars import ContextVar
from dataclasses import dataclass
from typing import Callable, Iterator, Optional

import torch

from tba.model.mtrnn import MTRNN, Sizes, group_rates, prediction_loss


# How a fit shows its progress: bar(label, epochs) -> an object with update(), set_postfix(**values)
# and close() (tqdm's), installed around the training by whoever runs it (the stage runner
# installs tba/progress.py's, tba/pipeline.py `run`); with none installed a fit shows nothing.
# One rule for every fit however deep the call that reaches it, so no training function
# carries the callback through its arguments.
_SHOWN: ContextVar[Optional[Callable]] = ContextVar("tba_fit_progress", default=None)


@contextmanager
def showing(bar: Callable) -> Iterator[None]:
    """Within it, every fit shows its progress through bar(label, epochs)."""
    token = _SHOWN.set(bar)
    try:
        yield
    finally:
        _SHOWN.reset(token)


class _Unseen:
    """A bar that shows nothing (no `showing` around the fit)."""

    def update(self, k: int = 1) -> None: ...

    def set_postfix(self, **values) -> None: ...

    def close(self) -> None: ...


def training_feedback(m, s: Sizes) -> torch.Tensor:
    """(io,) the feedback rate of each IO unit in training and recognition: mtrnn.feedback on
    the joints, mtrnn.feedback_features on the features (null: mtrnn.feedback, the paper)."""
    features = m.feedback if m.feedback_features is None else m.feedback_features
    return group_rates(s, features, m.feedback)


def loss_weights(m, s: Sizes) -> torch.Tensor:
    """(io,) the loss weight of each IO unit: 1 per feature, mtrnn.joint_weight per joint."""
    return group_rates(s, 1.0, m.joint_weight)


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


@dataclass(frozen=True)
class Schedule:
    """How fit() trains, beyond which tensors: the loss's terms and the optimiser's settings."""

    epochs: int
    lr: float  # Adam's rate ...
    body_lr: Optional[float] = None  # ... and, where given, the rate of the body's weights (W, b) among the trained
    steps: Optional[int] = None  # the first this many predictions count (None: all T - 1)
    weights: Optional[torch.Tensor] = None  # (io,) each IO unit's weight in the loss (None: 1)
    cs0_penalty: float = 0.0  # lambda of the prior lambda |Cs(0)|^2, when Cs(0) is trained
    batch: int = 0  # 0 < batch < B: each epoch one update on this many sequences drawn at random
    seed: int = 0  # ... drawn by a generator of this seed, as is the input noise
    input_noise: float = 0.0  # std of the Gaussian noise on what the network reads (`noisy`)
    object_map: Optional[torch.Tensor] = None  # (F, 2) A of the object loss (`object_error`) ...
    object_weight: float = 0.0  # ... and its weight
    score_every: int = 0  # with fit's `score`: epochs between two scores
    report_every: int = 50  # epochs between two rows of the learning curve


def fit(model: MTRNN, teacher: torch.Tensor, cs0: torch.Tensor, pb: torch.Tensor, train: list[torch.Tensor],
        feedback: float | torch.Tensor, schedule: Schedule, *, cs0_index: Optional[torch.Tensor] = None,
        pb_index: Optional[torch.Tensor] = None, score: Optional[Callable[[], float]] = None,
        report: Optional[Callable[[dict], None]] = None, label: str = "BPTT") -> list[dict]:
    """Adam on the tensors in `train`, minimising the (`weights`ed) prediction error of the
    first `steps` predictions, plus `cs0_penalty` times the mean squared Cs(0) potential when
    Cs(0) is trained (a prior that keeps Cs(0) from storing each sequence's answer), plus
    `object_weight` times the squared error of the object's position the features imply; the
    curve's loss stays the prediction error alone, comparable across recipes (settings: the
    Schedule).

    teacher (B, T, io); pb (B, pb) and cs0 (B, slow), or with `cs0_index` (B,) cs0 (M, slow)
    shared by the rows that index the same entry (likewise pb (K, pb) with `pb_index`), are
    updated in place when listed.
    With `score` (lower is better, e.g. a validation error) every `score_every` epochs, the
    tensors end at their best-scoring values (model selection / early stopping). With
    0 < `batch` < B an epoch costs the same however much data there is. With `input_noise`,
    each update reads its teacher plus Gaussian noise and is scored against the clean teacher.
    `report(row)` sees each row of the curve; `label` names its progress line (`showing`).
    Returns the learning curve [{step, seconds, loss[, score]}].
    """
    c = schedule
    epochs, steps, weights, batch, input_noise = c.epochs, c.steps, c.weights, c.batch, c.input_noise
    object_map, object_weight, cs0_penalty = c.object_map, c.object_weight, c.cs0_penalty
    body = [t for t in train if any(t is p for p in model.body_parameters())] if c.body_lr else []
    rest = [t for t in train if not any(t is p for p in body)]
    opt = torch.optim.Adam([{"params": rest}] + ([{"params": body, "lr": c.body_lr}] if body else []), lr=c.lr)
    curve, start = [], time.perf_counter()
    penalise = cs0_penalty > 0 and any(cs0 is t for t in train)
    best, best_score = None, float("inf")
    shown = _SHOWN.get()
    bar = shown(label, epochs) if shown is not None else _Unseen()
    B = len(teacher)
    draw = torch.Generator().manual_seed(c.seed)
    with only_training(model, train), closing(bar):
        for epoch in range(1, epochs + 1):
            opt.zero_grad(set_to_none=True)
            rows_cs0 = cs0 if cs0_index is None else cs0[cs0_index]  # (B, slow)
            rows_pb = pb if pb_index is None else pb[pb_index]  # (B, pb)
            if 0 < batch < B:  # (batch,) the sequences of this update
                pick = torch.randperm(B, generator=draw)[:batch].to(teacher.device)
                x, rows_cs0, rows_pb = teacher[pick], rows_cs0[pick], rows_pb[pick]
            else:
                x = teacher
            inputs = noisy(x, input_noise, draw)  # (B, T, io) what the network reads; x stays the target
            pred = model(inputs, rows_cs0, rows_pb, feedback, steps)  # (B, S, io)
            loss = prediction_loss(pred, x, weights=weights)
            total = loss + cs0_penalty * (cs0 ** 2).mean() if penalise else loss  # L + lambda |Cs(0)|^2
            if object_map is not None and object_weight > 0:  # + w_o mean ((y_f - x_f) A)^2
                total = total + object_weight * object_error(pred, x, object_map)
            total.backward()
            opt.step()
            bar.update()
            row = None
            if score is not None and c.score_every and (epoch % c.score_every == 0 or epoch == epochs):
                value = float(score())
                row = {"step": epoch, "seconds": time.perf_counter() - start, "loss": loss.item(), "score": value}
                if value < best_score:
                    best_score, best = value, [t.detach().clone() for t in train]
            if epoch % c.report_every == 0 or epoch == epochs:
                row = row or {"step": epoch, "seconds": time.perf_counter() - start, "loss": loss.item()}
            if row is not None:
                curve.append(row)
                bar.set_postfix(loss=f"{row['loss']:.5f}")
                if report:
                    report(row)
    if best is not None:
        with torch.no_grad():
            for t, b in zip(train, best):
                t.copy_(b)
    return curve


RIDGE = 0.01  # (assumed)


def object_map(features: torch.Tensor, position: torch.Tensor) -> torch.Tensor:
    """(F, 2) A: the least-squares linear map from frames' features (N, F) to the object's
    position (N, 2), both centred: (f - mean f) A ~ p - mean p. Linear, so a feature error e
    maps to the position error e A whatever the frame. Ridge-regularised at RIDGE times the
    features' mean variance: directions the features hardly vary in would otherwise get large
    coefficients, and the loss would chase a prediction's noise there."""
    f, p = (features - features.mean(0)).double(), (position - position.mean(0)).double()
    n, F = f.shape
    gram = f.T @ f / n + RIDGE * f.var(0).mean() * torch.eye(F, dtype=f.dtype)  # (F, F)
    return torch.linalg.solve(gram, f.T @ p / n).float()  # (F, 2)


def object_error(pred: torch.Tensor, teacher: torch.Tensor, A: torch.Tensor) -> torch.Tensor:
    """Mean over sequences, steps and the two coordinates of ((y_f(t) - teacher_f(t+1)) A)^2:
    the squared miss of the object's position implied by the predicted features (B, S, io)
    against the teacher's, in A's units."""
    F, S = A.shape[0], pred.shape[1]
    return (((pred[..., :F] - teacher[:, 1:S + 1, :F]) @ A.to(pred)) ** 2).mean()


def noisy(teacher: torch.Tensor, std: float, generator: torch.Generator) -> torch.Tensor:
    """teacher (B, T, io) + N(0, std^2) per entry (EIPL's denoising teacher forcing); the
    teacher itself when std is 0. Only the inputs get it: the loss compares with the clean
    teacher, so the network learns to predict the true next step from a corrupted present."""
    if std <= 0:
        return teacher
    return teacher + std * torch.randn(teacher.shape, generator=generator).to(teacher)


def mse(model: MTRNN, teacher: torch.Tensor, cs0: torch.Tensor, pb: torch.Tensor, feedback: float | torch.Tensor,
        start: int = 0) -> float:
    """Prediction MSE of the whole sequence, counting predictions from step `start` on."""
    with torch.no_grad():
        return prediction_loss(model(teacher, cs0, pb, feedback), teacher, start).item()
