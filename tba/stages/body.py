"""Stage `body`: the MTRNN body model learnt from bare-hand babbling (docs/method.md, "Body model").

Runs or reuses the features stage (which runs or reuses babbling) and the body's own
bare-hand babbling (mtrnn.body_motions=own: motions no tool's data set shares, so that PB
is later fitted on motions the body never trained on, the bare hand's included), turns each
sequence into a teacher sequence, and trains W, b and every training sequence's Cs(0) by
BPTT on the training sequences of the one split (intersected with babble.select).

Held-out score, the headline `body.heldout_mse`: with every weight fixed, Cs(0) is
recognised from the first mtrnn.prefix_steps steps of each held-out sequence and the rest
is predicted closed loop (feedback 1), as generation will run. Beside it: the same for
holding the last prefix frame (the persistence baseline), and the older, optimistic
numbers with Cs(0) fitted to the whole sequence (`*.full_fit_*`).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Optional

import numpy as np
import torch

from tba import cache, figures, recording, tracking
from tba.config import BodyMotions, ConfigError, Motions, select
from tba.features import readout
from tba.model import checkpoint, fit, recognition, teacher
from tba.model.mtrnn import MTRNN, Sizes, forward_model
from tba.sim.dataset import partition, split_sequences
from tba.stages import babble as babble_stage
from tba.stages import features as features_stage
from tba.stages import runner
from tba.validate import validate

STAGE = "body"
VERSION = 2
KEY = ["mtrnn.fast", "mtrnn.slow", "mtrnn.pb", "mtrnn.tau_io", "mtrnn.tau_fast", "mtrnn.tau_slow", "mtrnn.feedback",
       "mtrnn.feedback_features", "mtrnn.joint_weight", "mtrnn.cs0_penalty", "mtrnn.validation_fraction",
       "mtrnn.select_every", "mtrnn.select_recognition_epochs", "mtrnn.body_batch", "mtrnn.body_motions",
       "mtrnn.lr", "mtrnn.body_epochs", "mtrnn.recognition_epochs", "mtrnn.pb_lr", "mtrnn.prefix_steps",
       "mtrnn.seed", "babble.select", "babble.select_min_px", "split"]
CODE = ["tba.model.mtrnn", "tba.model.fit", "tba.model.recognition", "tba.model.teacher", "tba.model.checkpoint",
        "tba.sim.dataset", "tba.features.readout"]


@dataclass
class BodyResult:
    model: MTRNN
    cs0: np.ndarray  # (len(train), slow) learnt Cs(0) of the training sequences
    train: np.ndarray  # babbling indices of the body's data set trained on
    heldout: np.ndarray  # ... held out (selected ones)
    path: Path
    cache_key: str
    cache_hit: bool
    run_id: Optional[str]
    metrics: dict
    features: "features_stage.FeaturesResult"
    data: "babble_stage.BabbleResult"  # the bare-hand babbling it learnt from


def data_cfg(cfg):
    """The config of the body's bare-hand babbling: its own motions (mtrnn.body_motions=own),
    which no tool's data set shares, mtrnn.body_sequences of them where set, or the tools'
    bare-hand set (shared)."""
    c = features_stage.tool_cfg(cfg, "bare")
    if cfg.mtrnn.body_motions == BodyMotions.own:
        c.babble.motions = Motions.body
        if cfg.mtrnn.body_sequences is not None:
            c.babble.sequences_per_pose = cfg.mtrnn.body_sequences // len(cfg.babble.initial_poses)
    return c


def upstream(cfg) -> list[tuple[str, str]]:
    return [("features", features_stage.cache_key(cfg)), ("bare", babble_stage.cache_key(data_cfg(cfg)))]


def cache_key(cfg) -> str:
    return cache.key(STAGE, VERSION, select(cfg, KEY), upstream(cfg), CODE)


def baselines(data: torch.Tensor, train: torch.Tensor, prefix: int) -> dict[str, float]:
    """What the closed-loop prediction after the prefix must beat: holding the last prefix
    frame, and the mean training sequence (each step's mean over training sequences)."""
    future = data[:, prefix + 1:]  # (B, T - prefix - 1, io)
    hold = ((future - data[:, prefix:prefix + 1]) ** 2).mean().item()
    mean = ((future - train.mean(0, keepdim=True)[:, prefix + 1:]) ** 2).mean().item()
    return {"body.baseline.hold_prefix_mse": hold, "body.baseline.mean_sequence_mse": mean}


def validation_split(train: np.ndarray, fraction: float, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """(trained on, set aside for model selection) among the training indices `train`."""
    if fraction <= 0 or len(train) < 2:
        return train, train[:0]
    keep, aside = split_sequences(len(train), fraction, seed)
    return train[keep], train[aside]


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


def _train(cfg, st: runner.Stage, feat, bare: dict) -> tuple[MTRNN, torch.Tensor, np.ndarray, np.ndarray, list]:
    m, ex = cfg.mtrnn, feat.extractor
    train, held = partition(bare, cfg.split, cfg.babble)
    train, aside = validation_split(train, m.validation_fraction if m.select_every else 0.0, m.seed)
    if len(train) < 1 or len(held) < 1:
        raise ConfigError(f"babble.select={cfg.babble.select.value} leaves {len(train)} training and {len(held)} "
                          f"held-out bare-hand sequences: babble more (babble.sequences_per_pose)")
    train_x, held_x = teacher.make(ex, bare, train), teacher.make(ex, bare, held)
    torch.manual_seed(m.seed)
    model = MTRNN(Sizes.from_config(cfg), torch.Generator().manual_seed(m.seed))
    s = model.sizes
    cs0 = torch.zeros(len(train_x), s.slow)
    zero = lambda n: torch.zeros(n, s.pb)  # noqa: E731
    feedback = fit.training_feedback(m, s)
    score = None
    if len(aside):  # model selection on motions set aside: the forward model's feature error
        aside_x = teacher.make(ex, bare, aside)
        score = lambda: recognition.forward_errors(  # noqa: E731
            model, aside_x, recognition.from_motion(model, aside_x, m.select_recognition_epochs, m.pb_lr,
                                                    label="selection").cs0, zero(len(aside_x)))["all"]
    curve = fit.fit(model, train_x, cs0, zero(len(train_x)), [*model.body_parameters(), cs0], feedback,
                    m.body_epochs, m.lr, label="body", weights=fit.loss_weights(m, s), cs0_penalty=m.cs0_penalty,
                    score=score, score_every=m.select_every, batch=m.body_batch, seed=m.seed)
    cs0 = cs0.detach()
    full = recognition.recognise(model, held_x, m.recognition_epochs, m.pb_lr, feedback, with_pb=False,
                                 label="recognition (held out)")
    honest, _ = recognition.prefix_scores(model, held_x, m.recognition_epochs, m.pb_lr, feedback,
                                          m.prefix_steps, with_pb=False)
    reader, _ = features_stage.pixel_readout(cfg, feat)
    scored = [r for r in curve if "score" in r]
    metrics = {
        "body.heldout_mse": honest,
        **baselines(held_x, train_x, m.prefix_steps),
        **fidelity(cfg, model, held_x, train_x, cs0, reader, bare["object_px"][held], "body.fidelity",
                   m.recognition_epochs),
        "body.heldout_mse.full_fit_open_loop": fit.mse(model, held_x, full.cs0, zero(len(held_x)), 0.0),
        "body.heldout_mse.full_fit_closed_loop": fit.mse(model, held_x, full.cs0, zero(len(held_x)), 1.0),
        "body.train_mse": fit.mse(model, train_x, cs0, zero(len(train_x)), feedback),
        "body.train_mse.open_loop": fit.mse(model, train_x, cs0, zero(len(train_x)), 0.0),
        "body.train_mse.closed_loop": fit.mse(model, train_x, cs0, zero(len(train_x)), 1.0),
        "body.train_mse.forward_model": fit.mse(model, train_x, cs0, zero(len(train_x)), forward_model(s)),
        "body.train_seconds": curve[-1]["seconds"],
        "body.sequences.train": float(len(train)),
        "body.sequences.validation": float(len(aside)),
        "body.sequences.heldout": float(len(held)),
    }
    if scored:
        best = min(scored, key=lambda r: r["score"])
        metrics.update({"body.selected_epoch": float(best["step"]), "body.selection_score": best["score"]})
    st.save_metrics(metrics)
    curve_figure(st.output("figures", "body_learning_curve.png"), curve)
    recording.predictions(st.output("recordings", "body.rrd"), model, ex, held_x, full.cs0,
                          m.record_sequences, st.run.run_id)
    return model, cs0, train, held, curve


def load(cfg) -> Optional[BodyResult]:
    """The cached body model with its upstream results, without a run; None if absent."""
    path = cache.entry(cfg.paths.cache, STAGE, cache_key(cfg)) / "body.npz"
    feat = features_stage.load(cfg) if path.exists() else None
    bare = babble_stage.load(data_cfg(cfg)) if feat is not None else None
    if bare is None:
        return None
    model = MTRNN(Sizes.from_config(cfg))
    arrays, _ = checkpoint.load(path, model)
    return BodyResult(model, arrays["cs0"], arrays["train"], arrays["heldout"], path, cache_key(cfg),
                      True, None, {}, feat, bare)


def _bare_data(cfg, feat, hit: bool, parent: str):
    """The bare-hand babbling the body learns from: the tools' set (shared), or its own."""
    if cfg.mtrnn.body_motions == BodyMotions.shared:
        return feat.data["bare"]
    return (babble_stage.load(data_cfg(cfg)) if hit else None) or babble_stage.run(data_cfg(cfg), quiet=True,
                                                                                   parent=parent)


def run(cfg, quiet: bool = False, parent: Optional[str] = None) -> BodyResult:
    validate(cfg)
    key = cache_key(cfg)
    with runner.begin(cfg, STAGE, key, "body.npz", tool="bare", run_name="body", parent=parent) as st:
        pid = st.run.run_id
        feat = (features_stage.load(cfg) if st.hit else None) or features_stage.run(cfg, quiet=True, parent=pid)
        bare = _bare_data(cfg, feat, st.hit, pid)
        model = MTRNN(Sizes.from_config(cfg))
        if st.hit:
            arrays, meta = checkpoint.load(st.main, model)
            cs0, train, held, curve = arrays["cs0"], arrays["train"], arrays["heldout"], meta["curve"]
        else:
            model, cs0, train, held, curve = _train(cfg, st, feat, bare.arrays)
            cs0 = cs0.numpy()
            checkpoint.save(st.main, model, {"cs0": cs0, "train": train, "heldout": held},
                            {"cache_key": key, "curve": curve})
        st.publish()
        tracking.log_curve(st.run, curve, "body.curve", ("loss",))
    if not quiet:
        mt = st.metrics
        rrd = st.outputs / "recordings" / "body.rrd"
        print(runner.summary(st, f"body: MTRNN {model.sizes.n} nodes + {model.sizes.pb} PB on {len(train)} bare-hand "
                                 f"sequences; held out, closed loop after a {cfg.mtrnn.prefix_steps}-step prefix: "
                                 f"mse {mt['body.heldout_mse']:.5f} (holding the prefix's last frame "
                                 f"{mt['body.baseline.hold_prefix_mse']:.5f}, the mean sequence "
                                 f"{mt['body.baseline.mean_sequence_mse']:.5f})\n"
                                 f"  forward model on held-out motions (joints given, Cs(0) from them): final object "
                                 f"{mt['body.fidelity.final_px']:.2f} px (object stays {mt['body.fidelity.baseline.start_px']:.2f}, "
                                 f"true final frame read {mt['body.fidelity.readout_px']:.2f}); feature mse "
                                 f"{mt['body.fidelity.feature_mse']:.5f} (Cs(0) at the mean "
                                 f"{mt['body.fidelity.cs0_mean.feature_mse']:.5f}, mean sequence "
                                 f"{mt['body.fidelity.baseline.mean_sequence_mse']:.5f})",
                             {"checkpoint": st.main, "recording": f"{rrd}  (view: rerun {rrd})"}))
    return BodyResult(model, cs0, train, held, st.main, key, st.hit, st.run.run_id, st.metrics, feat, bare)


def curve_figure(path: Path, curve: list[dict]) -> Path:
    return figures.learning_curve(path, [([r["step"] for r in curve], [r["loss"] for r in curve], "epoch")],
                                  "training prediction MSE")
