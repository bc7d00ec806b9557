"""The body phase (docs/method.md, "Body model"): W, b and each training sequence's Cs(0)
learnt by BPTT from bare-hand (or any) sequences, with model selection on motions set aside.

`train` is a plain function of the mtrnn config and the teacher tensors, so that the body stage
and the planted-push bench (tba/bench/planted_push.py) train a body by the same code; `fit_body`
is the body stage's whole computation on babbling arrays: the split, the teachers, training and
the scores.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Optional

import numpy as np
import torch

from tba.config import ConfigError
from tba.model import body_scores, cells, fit, recognition, teacher
from tba.model.mtrnn import MTRNN, Sizes
from tba.sim.dataset import partition, split_sequences


def train_body(m, sizes: Sizes, train_x: torch.Tensor, aside_x: Optional[torch.Tensor] = None,
          label: str = "body", object_xy: Optional[torch.Tensor] = None) -> tuple[MTRNN, torch.Tensor, list[dict]]:
    """(model, Cs(0) (B, slow) of train_x (B, T, io), learning curve) under mtrnn config m.

    With motions set aside (aside_x), every m.select_every epochs their forward-model feature
    error (Cs(0) recognised from their joints alone) is scored and the best-scoring weights are
    kept. With m.object_weight > 0 the object's position in every training frame, object_xy
    (B, T, 2) in frame widths, gives the linear map of the object loss (fit.object_map)."""
    model = cells.build(sizes, torch.Generator().manual_seed(m.seed))  # its own generator: torch's global one untouched
    s = model.sizes
    cs0 = torch.zeros(len(train_x), s.slow)
    zero = lambda n: torch.zeros(n, s.pb)  # noqa: E731
    score = None
    if aside_x is not None and len(aside_x):
        score = lambda: recognition.forward_errors(  # noqa: E731
            model, aside_x, recognition.from_motion(model, aside_x, m.select_recognition_epochs, m.pb_lr,
                                                    label="selection").cs0, zero(len(aside_x)))["all"]
    A = None
    if m.object_weight > 0:
        if object_xy is None:
            raise ValueError("mtrnn.object_weight > 0 needs the object's position in every training frame")
        A = fit.object_map(train_x[..., :s.features].reshape(-1, s.features), object_xy.reshape(-1, 2))
    learnt = [] if s.ignores_cs0 else [cs0]  # a body that ignores Cs(0) has none to learn
    schedule = fit.Schedule(m.body_epochs, m.lr, weights=fit.loss_weights(m, s), cs0_penalty=m.cs0_penalty,
                            batch=m.body_batch, seed=m.seed, input_noise=m.input_noise, object_map=A,
                            object_weight=m.object_weight, score_every=m.select_every)
    curve = fit.fit(model, train_x, cs0, zero(len(train_x)), [*model.body_parameters(), *learnt],
                    fit.training_feedback(m, s), schedule, score=score, label=label)
    return model, cs0.detach(), curve


@dataclass
class BodyFit:
    model: MTRNN
    cs0: torch.Tensor  # (B, slow) the training sequences' Cs(0)
    train: np.ndarray  # indices of the babbling sequences trained on
    held: np.ndarray  # ... and held out (the one split)
    curve: list[dict]
    metrics: dict  # its scores by name (the body stage logs them as body.NAME)
    held_x: torch.Tensor  # (H, T, io) the held-out teachers ...
    held_cs0: torch.Tensor  # ... and their Cs(0) fitted whole (what a recording shows)


def validation_split(train: np.ndarray, fraction: float, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """(trained on, set aside for model selection) among the training indices `train`."""
    if fraction <= 0 or len(train) < 2:
        return train, train[:0]
    keep, aside = split_sequences(len(train), fraction, seed)
    return train[keep], train[aside]


def fit_body(cfg, ex, bare: dict, selection, reader) -> BodyFit:
    """The body of cfg.mtrnn learnt from the bare-hand babbling arrays `bare` within the
    babbling selection `selection` (the one split's training sequences, some set aside for
    model selection), its features from extractor `ex`, scored on the held-out sequences
    (object positions through the pixel readout `reader`)."""
    m = cfg.mtrnn
    train, held = partition(bare, cfg.split, selection)
    train, aside = validation_split(train, m.validation_fraction if m.select_every else 0.0, m.seed)
    if len(train) < 1 or len(held) < 1:
        raise ConfigError(f"mtrnn.body_select={m.body_select.value} leaves {len(train)} training and {len(held)} "
                          f"held-out bare-hand sequences: babble more (babble.sequences_per_pose)")
    train_x, held_x = teacher.make(ex, bare, train), teacher.make(ex, bare, held)
    aside_x = teacher.make(ex, bare, aside) if len(aside) else None
    model, cs0, curve = train_body(m, Sizes.from_config(cfg), train_x, aside_x,
                                   object_xy=teacher.object_position(bare, train))
    metrics, held_cs0 = body_scores.scores(cfg, model, train_x, held_x, cs0, fit.training_feedback(m, model.sizes),
                                           reader, bare["object_px"][held])
    metrics.update({"train_seconds": curve[-1]["seconds"], "sequences.train": float(len(train)),
                    "sequences.validation": float(len(aside)), "sequences.heldout": float(len(held))})
    best = min((r for r in curve if "score" in r), key=lambda r: r["score"], default=None)
    if best is not None:
        metrics.update({"selected_epoch": float(best["step"]), "selection_score": best["score"]})
    return BodyFit(model, cs0, train, held, curve, metrics, held_x, held_cs0)
