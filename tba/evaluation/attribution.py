"""Where the planner's error comes from, on the same goals: the extractor's reconstruction of
the goal image, the model's prediction of the goal episode's own motion, the planning loss,
and the predicted against the executed final features, each beside what knowing nothing
reaches (docs/method.md, "Where the error comes from")."""

from __future__ import annotations

import numpy as np
import torch

from tba.features import extractor as fx
from tba.model import fit, recognition


def attribution(cfg, gen, final_images: dict) -> tuple[dict, dict]:
    """Where the planner's error comes from, on the same goals, per tool: the extractor's
    reconstruction of the goal image (beside the mean goal image's), the model's closed-loop
    prediction of the goal episode's own motion (Cs(0) and PB recognised on it), the planning
    loss reached, and the predicted final features against the executed final frame's; the
    feature errors beside the mean goal's features (what a model that knows nothing reaches)."""
    a, tr = gen.arrays, gen.tools
    ex, model, m = tr.body.features.extractor, tr.model, cfg.mtrnn
    F = ex.n_features
    goal_img = a["goal_image"].astype(np.float32) / 255.0
    recon = ((fx.reconstruct(ex, a["goal_image"]) - goal_img) ** 2).mean((1, 2))
    mean_img = ((goal_img - goal_img.mean(0)) ** 2).mean((1, 2))
    x = torch.from_numpy(a["goal_teacher"])
    feedback = fit.training_feedback(m, model.sizes)
    r = recognition.recognise(model, x, m.recognition_epochs, m.pb_lr, feedback, label="evaluate: goals' own motion")
    with torch.no_grad():
        own = model(x, r.cs0, r.pb, 1.0)[:, -1, :F].numpy()
    own_final = ((own - a["goal_features"]) ** 2).mean(1)
    executed = fx.extract(ex, np.stack([final_images[i] for i in range(len(a["tool"]))]))
    pred_vs_exec = ((a["plan.prediction"][:, -1, :F] - executed) ** 2).mean(1)
    goal_vs_exec = ((a["goal_features"] - executed) ** 2).mean(1)
    # the feature-space answer that knows nothing of the motion: the mean goal's features
    mean_features = ((a["goal_features"] - a["goal_features"].mean(0)) ** 2).mean(1)
    per_goal = {"goal_recon_mse": recon, "goal_mean_image_mse": mean_img, "own_motion_final_mse": own_final,
                "goal_mean_features_mse": mean_features,
                "plan_loss": a["plan.loss"], "predicted_vs_executed_mse": pred_vs_exec,
                "goal_vs_executed_mse": goal_vs_exec}
    out = {"eval.attr.own_motion_fit_mse": fit.mse(model, x, r.cs0, r.pb, feedback)}
    for tool in [*dict.fromkeys(a["tool"]), "all"]:
        sel = np.ones(len(a["tool"]), bool) if tool == "all" else a["tool"] == tool
        for k, v in per_goal.items():
            out[f"eval.attr.{k}.{tool}"] = float(np.median(v[sel]))
    return out, per_goal


def mean_training_features(tr) -> np.ndarray:
    """(T, F) the mean training sequence's features: each step's mean over the PB training rows."""
    ex = tr.body.features.extractor
    train = tr.role == "train"
    feats = [fx.extract(ex, tr.data[str(t)].arrays["images"][tr.seq[train & (tr.tool == t)]])
             for t in dict.fromkeys(tr.tool[train])]
    return np.concatenate(feats).mean(0)
