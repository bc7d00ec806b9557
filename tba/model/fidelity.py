"""How well a body model predicts what a motion does, beside what knowing nothing reaches
(docs/method.md, "Body model"): the closed loop after a prefix against holding its last frame
and the mean training sequence, and the forward model on held-out motions (joints given,
features closed loop) in feature error and in pixels."""

from __future__ import annotations

import numpy as np
import torch

from tba.features import readout
from tba.model import recognition
from tba.model.mtrnn import MTRNN, forward_model


def baselines(data: torch.Tensor, train: torch.Tensor, prefix: int) -> dict[str, float]:
    """What the closed-loop prediction after the prefix must beat: holding the last prefix
    frame, and the mean training sequence (each step's mean over training sequences)."""
    future = data[:, prefix + 1:]  # (B, T - prefix - 1, io)
    hold = ((future - data[:, prefix:prefix + 1]) ** 2).mean().item()
    mean = ((future - train.mean(0, keepdim=True)[:, prefix + 1:]) ** 2).mean().item()
    return {"baseline.hold_prefix_mse": hold, "baseline.mean_sequence_mse": mean}


def fidelity(cfg, model: MTRNN, x: torch.Tensor, train_x: torch.Tensor, cs0_train: torch.Tensor, reader,
             px: np.ndarray, prefix: str, epochs: int) -> dict[str, float]:
    """The forward model on sequences x (B, T, io) it never trained on: their joints given, the
    features closed loop, Cs(0) recognised from the joints alone. Beside it: the same with Cs(0)
    at the training mean, and the mean training sequence; in pixels (the readout of the final
    predicted features against the true final object position px (B, T, 2)), beside the
    object's start (it does not move) and the readout of the true final frame."""
    m, s = cfg.mtrnn, model.sizes
    F = s.features
    zero = x.new_zeros(len(x), s.pb)
    r = recognition.from_motion(model, x, epochs, m.pb_lr, label="recognition (joints, held out)")
    mean_cs0 = cs0_train.mean(0, keepdim=True).expand(len(x), -1)
    own, at_mean = recognition.forward_errors(model, x, r.cs0, zero), recognition.forward_errors(model, x, mean_cs0, zero)
    mean_seq = (x[:, 1:, :F] - train_x[:, 1:, :F].mean(0, keepdim=True)) ** 2
    with torch.no_grad():
        final = model(x, r.cs0, zero, forward_model(s))[:, -1, :F].numpy()  # (B, F)
    predicted_px = readout.predict(reader, final)
    err = lambda a: float(np.median(np.linalg.norm(a - px[:, -1], axis=-1)))  # noqa: E731
    return {f"{prefix}.feature_mse": own["all"], f"{prefix}.final_feature_mse": own["final"],
            f"{prefix}.cs0_mean.feature_mse": at_mean["all"], f"{prefix}.cs0_mean.final_feature_mse": at_mean["final"],
            f"{prefix}.baseline.mean_sequence_mse": mean_seq.mean().item(),
            f"{prefix}.baseline.mean_sequence_final_mse": mean_seq[:, -1].mean().item(),
            f"{prefix}.final_px": err(predicted_px), f"{prefix}.baseline.start_px": err(px[:, 0]),
            f"{prefix}.readout_px": err(readout.predict(reader, x[:, -1, :F].numpy()))}


def tool_fidelity(cfg, model: MTRNN, x: torch.Tensor, pb: torch.Tensor, groups: dict[str, np.ndarray], reader,
                  px: np.ndarray, epochs: int) -> dict[str, float]:
    """The forward model as planning uses it, on tools' sequences x (B, T, io) no PB was trained
    on: joints given, features closed loop, each row at its tool's PB (B, pb), Cs(0) recognised
    from the joints alone; in pixels (the readout of the final predicted features against the
    true final object px (B, T, 2)), beside "the object stays where it started". Scored, as
    goals are, on the rows whose object moved at least eval.min_displacement_px: per group
    (name -> (B,) mask) fidelity.<name>.final_px, .baseline.start_px and .sequences (the tools
    stage logs them under pb.)."""
    moved = np.linalg.norm(px[:, -1] - px[:, 0], axis=-1) >= cfg.eval.min_displacement_px  # (B,)
    keep = torch.from_numpy(moved)
    if not moved.any():
        return {}
    x, pb, px = x[keep], pb[keep], px[moved]
    r = recognition.from_motion(model, x, epochs, cfg.mtrnn.pb_lr, pb=pb, label="tools: Cs(0) from the joints")
    with torch.no_grad():
        final = model(x, r.cs0, pb, forward_model(model.sizes))[:, -1, :model.sizes.features].numpy()  # (B, F)
    err = np.linalg.norm(readout.predict(reader, final) - px[:, -1], axis=-1)
    stays = np.linalg.norm(px[:, 0] - px[:, -1], axis=-1)
    out = {}
    for name, sel in groups.items():
        sel = sel[moved]
        if sel.any():
            out.update({f"fidelity.{name}.final_px": float(np.median(err[sel])),
                        f"fidelity.{name}.baseline.start_px": float(np.median(stays[sel])),
                        f"fidelity.{name}.sequences": float(sel.sum())})
    return out
