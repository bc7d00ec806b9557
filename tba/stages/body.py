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
from tba.model import checkpoint, fit, recognition, teacher
from tba.model.mtrnn import MTRNN, Sizes
from tba.sim.dataset import partition
from tba.stages import babble as babble_stage
from tba.stages import features as features_stage
from tba.stages import runner
from tba.validate import validate

STAGE = "body"
VERSION = 2
KEY = ["mtrnn.fast", "mtrnn.slow", "mtrnn.pb", "mtrnn.tau_io", "mtrnn.tau_fast", "mtrnn.tau_slow", "mtrnn.feedback",
       "mtrnn.body_motions",
       "mtrnn.lr", "mtrnn.body_epochs", "mtrnn.recognition_epochs", "mtrnn.pb_lr", "mtrnn.prefix_steps",
       "mtrnn.seed", "babble.select", "babble.select_min_px", "split"]
CODE = ["tba.model.mtrnn", "tba.model.fit", "tba.model.recognition", "tba.model.teacher", "tba.model.checkpoint",
        "tba.sim.dataset"]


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
    which no tool's data set shares, or the tools' bare-hand set (shared)."""
    c = features_stage.tool_cfg(cfg, "bare")
    if cfg.mtrnn.body_motions == BodyMotions.own:
        c.babble.motions = Motions.body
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


def _train(cfg, st: runner.Stage, ex, bare: dict) -> tuple[MTRNN, torch.Tensor, np.ndarray, np.ndarray, list]:
    m = cfg.mtrnn
    train, held = partition(bare, cfg.split, cfg.babble)
    if len(train) < 1 or len(held) < 1:
        raise ConfigError(f"babble.select={cfg.babble.select.value} leaves {len(train)} training and {len(held)} "
                          f"held-out bare-hand sequences: babble more (babble.sequences_per_pose)")
    train_x, held_x = teacher.make(ex, bare, train), teacher.make(ex, bare, held)
    torch.manual_seed(m.seed)
    model = MTRNN(Sizes.from_config(cfg), torch.Generator().manual_seed(m.seed))
    cs0 = torch.zeros(len(train_x), model.sizes.slow)
    zero = lambda n: torch.zeros(n, model.sizes.pb)  # noqa: E731
    curve = fit.fit(model, train_x, cs0, zero(len(train_x)), [*model.body_parameters(), cs0], m.feedback,
                    m.body_epochs, m.lr, label="body")
    cs0 = cs0.detach()
    full = recognition.recognise(model, held_x, m.recognition_epochs, m.pb_lr, m.feedback, with_pb=False,
                                 label="recognition (held out)")
    honest, _ = recognition.prefix_scores(model, held_x, m.recognition_epochs, m.pb_lr, m.feedback,
                                          m.prefix_steps, with_pb=False)
    metrics = {
        "body.heldout_mse": honest,
        **baselines(held_x, train_x, m.prefix_steps),
        "body.heldout_mse.full_fit_open_loop": fit.mse(model, held_x, full.cs0, zero(len(held_x)), 0.0),
        "body.heldout_mse.full_fit_closed_loop": fit.mse(model, held_x, full.cs0, zero(len(held_x)), 1.0),
        "body.train_mse": fit.mse(model, train_x, cs0, zero(len(train_x)), m.feedback),
        "body.train_mse.open_loop": fit.mse(model, train_x, cs0, zero(len(train_x)), 0.0),
        "body.train_mse.closed_loop": fit.mse(model, train_x, cs0, zero(len(train_x)), 1.0),
        "body.train_seconds": curve[-1]["seconds"],
        "body.sequences.train": float(len(train)),
        "body.sequences.heldout": float(len(held)),
    }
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
            model, cs0, train, held, curve = _train(cfg, st, feat.extractor, bare.arrays)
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
                                 f"{mt['body.baseline.mean_sequence_mse']:.5f})",
                             {"checkpoint": st.main, "recording": f"{rrd}  (view: rerun {rrd})"}))
    return BodyResult(model, cs0, train, held, st.main, key, st.hit, st.run.run_id, st.metrics, feat, bare)


def curve_figure(path: Path, curve: list[dict]) -> Path:
    return figures.learning_curve(path, [([r["step"] for r in curve], [r["loss"] for r in curve], "epoch")],
                                  "training prediction MSE")
