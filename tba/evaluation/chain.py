"""The chain from goal image to executed outcome, each link in pixels (docs/method.md, "Evaluation").

A planner can lose the goal at any of four links; each is measured on the same goals, by the
same pixel readout of the features (tba/features/readout.py), beside a trivial answer:
(a) features: the object's position read off the goal image's features, against the truth;
    beside the object's usual place on training frames;
(b) fidelity: the goal episode's own motion, its joints given and the features closed loop
    (Cs(0) recognised from the joints, the tool's PB), the predicted final position against
    the simulator's; beside "the object stays where it started";
(c) consistency: the planned motion's predicted final position against where its execution
    left the object; beside "it stays where it started";
(d) success: the executed outcome within R px of the goal (the success metrics).
Methods that predict their motion's final pixel themselves (outcome_gp) get their own (c).
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import torch

from tba.features import readout
from tba.model import recognition
from tba.model.mtrnn import MTRNN, forward_model

LINKS = ("features", "fidelity", "consistency")


def own_motion(model: MTRNN, x: np.ndarray, pb: np.ndarray, epochs: int, lr: float) -> np.ndarray:
    """(B, T - 1, F) the forward model's predicted features for the goal episodes x (B, T, io):
    their recorded joints given, features closed loop from the start frame, Cs(0) recognised
    from the joints alone with the tool's PB (B, pb) fixed."""
    xt, pbt = torch.from_numpy(x), torch.from_numpy(pb).float()
    r = recognition.from_motion(model, xt, epochs, lr, pb=pbt, label="evaluate: Cs(0) of the goals' motions")
    with torch.no_grad():
        return model(xt, r.cs0, pbt, forward_model(model.sizes))[..., :model.sizes.features].numpy()


def positions(reader, model: MTRNN, a: dict, epochs: int, lr: float) -> tuple[dict[str, np.ndarray], np.ndarray]:
    """Per goal (B, 2) pixel positions: read off the goal image's features, predicted for the
    goal's own motion, predicted for the planned motion (its rollout's final features); and
    the own motion's predicted features (B, T - 1, F)."""
    F = model.sizes.features
    own = own_motion(model, a["goal_teacher"], a["tool_pb"], epochs, lr)
    return {"goal_read": readout.predict(reader, a["goal_features"]),
            "own_motion_pred": readout.predict(reader, own[:, -1]),
            "plan_pred": readout.predict(reader, a["plan.prediction"][:, -1, :F])}, own


def feature_columns(own: np.ndarray, x: np.ndarray, mean_sequence: np.ndarray) -> dict[str, np.ndarray]:
    """Per goal, the own motion's feature error over every predicted step, beside the mean
    training sequence's (T, F) on the same steps."""
    F = own.shape[-1]
    truth = x[:, 1:, :F]
    return {"chain_fidelity_feature_mse": ((own - truth) ** 2).mean((1, 2)),
            "chain_fidelity_feature_mean_sequence_mse": ((mean_sequence[None, 1:] - truth) ** 2).mean((1, 2))}


def columns(pos: dict, usual: np.ndarray, start: np.ndarray, goal: np.ndarray,
            achieved: np.ndarray) -> dict[str, np.ndarray]:
    """Per goal, each link's error (px) and its baseline's: the planner's rows of goals.csv."""
    d = lambda p, q: np.linalg.norm(p - q, axis=-1)  # noqa: E731
    return {"chain_features_px": d(pos["goal_read"], goal), "chain_features_usual_px": d(usual[None], goal),
            "chain_fidelity_px": d(pos["own_motion_pred"], goal), "chain_fidelity_start_px": d(start, goal),
            "chain_consistency_px": d(pos["plan_pred"], achieved), "chain_consistency_start_px": d(start, achieved),
            **{f"{k}_{c}": v[:, i] for k, v in pos.items() for i, c in enumerate("uv")}}


def metrics(plan_rows: pd.DataFrame) -> dict[str, float]:
    """eval.chain.<link>_px.<tool> and eval.chain.<link>_baseline_px.<tool>: medians over the
    planner's rows of goals.csv, per tool and over all goals; the fidelity's feature error
    (mean over goals and steps) beside the mean training sequence's."""
    baseline = {"features": "chain_features_usual_px", "fidelity": "chain_fidelity_start_px",
                "consistency": "chain_consistency_start_px"}
    out = {}
    groups = [*plan_rows.groupby("tool", sort=False), ("all", plan_rows)]
    for tool, g in groups:
        for link in LINKS:
            out[f"eval.chain.{link}_px.{tool}"] = float(g[f"chain_{link}_px"].median())
            out[f"eval.chain.{link}_baseline_px.{tool}"] = float(g[baseline[link]].median())
        out[f"eval.chain.fidelity_feature_mse.{tool}"] = float(g["chain_fidelity_feature_mse"].mean())
        out[f"eval.chain.fidelity_feature_baseline_mse.{tool}"] = float(g["chain_fidelity_feature_mean_sequence_mse"].mean())
    return out


def predicted_metrics(table: pd.DataFrame) -> dict[str, float]:
    """eval.chain.consistency_px.<method>.<tool> (and _baseline_px: it stays where it started),
    medians over the goals of each method whose rows of goals.csv carry its own predicted pixel."""
    out = {}
    for m, rows in table[table.predicted_u.notna()].groupby("method", sort=False):
        pred, achieved = rows[["predicted_u", "predicted_v"]].to_numpy(), rows[["achieved_u", "achieved_v"]].to_numpy()
        miss = pd.Series(np.linalg.norm(pred - achieved, axis=1), rows.index)
        stays = pd.Series(np.linalg.norm(rows[["start_u", "start_v"]].to_numpy() - achieved, axis=1), rows.index)
        for tool, idx in [*rows.groupby("tool", sort=False).groups.items(), ("all", rows.index)]:
            out[f"eval.chain.consistency_px.{m}.{tool}"] = float(miss[idx].median())
            out[f"eval.chain.consistency_baseline_px.{m}.{tool}"] = float(stays[idx].median())
    return out
