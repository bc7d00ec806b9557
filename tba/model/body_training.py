"""The body phase (docs/method.md, "Body model"): W, b and each training sequence's Cs(0)
learnt by BPTT from bare-hand (or any) sequences, with model selection on motions set aside.

A plain function of the mtrnn config and the teacher tensors, so that the body stage and the
planted-push bench (tba/bench/planted_push.py) train a body by the same code.
"""

from __future__ import annotations

from typing import Optional

import torch

from tba.model import fit, recognition
from tba.model.mtrnn import MTRNN, Sizes


def train(m, sizes: Sizes, train_x: torch.Tensor, aside_x: Optional[torch.Tensor] = None,
          label: str = "body", object_xy: Optional[torch.Tensor] = None) -> tuple[MTRNN, torch.Tensor, list[dict]]:
    """(model, Cs(0) (B, slow) of train_x (B, T, io), learning curve) under mtrnn config m.

    With motions set aside (aside_x), every m.select_every epochs their forward-model feature
    error (Cs(0) recognised from their joints alone) is scored and the best-scoring weights are
    kept. With m.object_weight > 0 the object's position in every training frame, object_xy
    (B, T, 2) in frame widths, gives the linear map of the object loss (fit.object_map)."""
    torch.manual_seed(m.seed)
    model = MTRNN(sizes, torch.Generator().manual_seed(m.seed))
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
    curve = fit.fit(model, train_x, cs0, zero(len(train_x)), [*model.body_parameters(), *learnt],
                    fit.training_feedback(m, s), m.body_epochs, m.lr, label=label,
                    weights=fit.loss_weights(m, s), cs0_penalty=m.cs0_penalty, score=score,
                    score_every=m.select_every, batch=m.body_batch, seed=m.seed, input_noise=m.input_noise,
                    object_map=A, object_weight=m.object_weight)
    return model, cs0.detach(), curve
