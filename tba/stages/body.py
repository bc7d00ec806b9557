"""Stage `body`: the MTRNN body model learnt from bare-hand babbling (docs/method.md, "Body model").

Runs or reuses the features stage (which runs or reuses babbling), turns each bare-hand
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
from tba.config import ConfigError, select
from tba.model import checkpoint, fit, recognition, teacher
from tba.model.mtrnn import MTRNN, Sizes
from tba.sim.dataset import partition
from tba.stages import features as features_stage
from tba.stages import runner
from tba.validate import validate

STAGE = "body"
VERSION = 2
KEY = ["mtrnn.fast", "mtrnn.slow", "mtrnn.pb", "mtrnn.tau_io", "mtrnn.tau_fast", "mtrnn.tau_slow", "mtrnn.feedback",
       "mtrnn.lr", "mtrnn.body_epochs", "mtrnn.recognition_epochs", "mtrnn.pb_lr", "mtrnn.prefix_steps",
       "mtrnn.seed", "babble.select", "split"]
CODE = ["tba.model.mtrnn", "tba.model.fit", "tba.model.recognition", "tba.model.teacher", "tba.model.checkpoint",
        "tba.sim.dataset"]


@dataclass
class BodyResult:
    model: MTRNN
    cs0_by_sequence: np.ndarray  # (N_babbled, slow) Cs(0) of every bare-hand sequence: learnt or recognised
    train: np.ndarray  # bare-hand babbling indices trained on
    heldout: np.ndarray  # ... held out (selected ones)
    path: Path
    cache_key: str
    cache_hit: bool
    run_id: Optional[str]
    metrics: dict
    features: "features_stage.FeaturesResult"


def upstream(cfg) -> list[tuple[str, str]]:
    bare = features_stage.tool_cfg(cfg, "bare")
    from tba.stages import babble as babble_stage

    return [("features", features_stage.cache_key(cfg)), ("bare", babble_stage.cache_key(bare))]


def cache_key(cfg) -> str:
    return cache.key(STAGE, VERSION, select(cfg, KEY), upstream(cfg), CODE)


def baselines(data: torch.Tensor, train: torch.Tensor, prefix: int) -> dict[str, float]:
    """What the closed-loop prediction after the prefix must beat: holding the last prefix
    frame, and the mean training sequence (each step's mean over training sequences)."""
    future = data[:, prefix + 1:]  # (B, T - prefix - 1, io)
    hold = ((future - data[:, prefix:prefix + 1]) ** 2).mean().item()
    mean = ((future - train.mean(0, keepdim=True)[:, prefix + 1:]) ** 2).mean().item()
    return {"body.baseline.hold_prefix_mse": hold, "body.baseline.mean_sequence_mse": mean}


def _train(cfg, st: runner.Stage, feat) -> tuple[MTRNN, np.ndarray, np.ndarray, np.ndarray, list[dict]]:
    m = cfg.mtrnn
    bare = feat.data["bare"].arrays
    train, held = partition(bare, cfg.split, cfg.babble.select)
    if len(train) < 1 or len(held) < 1:
        raise ConfigError(f"babble.select={cfg.babble.select.value} leaves {len(train)} training and {len(held)} "
                          f"held-out bare-hand sequences: babble more (babble.sequences_per_pose)")
    train_x, held_x = teacher.make(feat.extractor, bare, train), teacher.make(feat.extractor, bare, held)
    torch.manual_seed(m.seed)
    model = MTRNN(Sizes.from_config(cfg), torch.Generator().manual_seed(m.seed))
    cs0 = torch.zeros(len(train_x), model.sizes.slow)
    zero = lambda n: torch.zeros(n, model.sizes.pb)  # noqa: E731
    curve = fit.fit(model, train_x, cs0, zero(len(train_x)), [*model.body_parameters(), cs0], m.feedback,
                    m.body_epochs, m.lr, label="body")
    cs0 = cs0.detach()
    rec = lambda x, **kw: recognition.recognise(model, x, m.recognition_epochs, m.pb_lr, m.feedback,  # noqa: E731
                                                with_pb=False, **kw)
    full = rec(held_x, label="recognition (held out)")
    honest, _ = recognition.prefix_scores(model, held_x, m.recognition_epochs, m.pb_lr, m.feedback,
                                          m.prefix_steps, with_pb=False)
    # Cs(0) of every babbled bare-hand sequence, for the tools phase to reuse (mtrnn.tools_cs0=body)
    by_seq = np.zeros((bare["joints"].shape[0], model.sizes.slow), np.float32)
    by_seq[train], by_seq[held] = cs0.numpy(), full.cs0.numpy()
    rest = np.setdiff1d(np.arange(len(by_seq)), np.concatenate([train, held]))
    if len(rest):
        by_seq[rest] = rec(teacher.make(feat.extractor, bare, rest), label="recognition (unselected)").cs0.numpy()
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
    recording.predictions(st.output("recordings", "body.rrd"), model, feat.extractor, held_x, full.cs0,
                          m.record_sequences, st.run.run_id)
    return model, by_seq, train, held, curve


def load(cfg) -> Optional[BodyResult]:
    """The cached body model with its upstream results, without a run; None if absent."""
    path = cache.entry(cfg.paths.cache, STAGE, cache_key(cfg)) / "body.npz"
    feat = features_stage.load(cfg) if path.exists() else None
    if feat is None:
        return None
    model = MTRNN(Sizes.from_config(cfg))
    arrays, _ = checkpoint.load(path, model)
    return BodyResult(model, arrays["cs0_by_sequence"], arrays["train"], arrays["heldout"], path, cache_key(cfg),
                      True, None, {}, feat)


def run(cfg, quiet: bool = False, parent: Optional[str] = None) -> BodyResult:
    validate(cfg)
    key = cache_key(cfg)
    with runner.begin(cfg, STAGE, key, "body.npz", tool="bare", run_name="body", parent=parent) as st:
        if st.hit:
            feat = features_stage.load(cfg) or features_stage.run(cfg, quiet=True, parent=st.run.run_id)
            model = MTRNN(Sizes.from_config(cfg))
            arrays, meta = checkpoint.load(st.main, model)
            by_seq, train, held, curve = arrays["cs0_by_sequence"], arrays["train"], arrays["heldout"], meta["curve"]
        else:
            feat = features_stage.run(cfg, quiet=True, parent=st.run.run_id)
            model, by_seq, train, held, curve = _train(cfg, st, feat)
            checkpoint.save(st.main, model, {"cs0_by_sequence": by_seq, "train": train, "heldout": held},
                            {"cache_key": key, "curve": curve})
        st.publish()
        tracking.log_curve(st.run, curve, "body.curve", ("loss",))
    if not quiet:
        mt = st.metrics
        rrd = st.outputs / "recordings" / "body.rrd"
        print(runner.summary(st, f"body: MTRNN {model.sizes.n} nodes + {model.sizes.pb} PB on {len(train)} bare-hand "
                                 f"sequences; held out, closed loop after a {cfg.mtrnn.prefix_steps}-step prefix: "
                                 f"mse {mt['body.heldout_mse']:.5f} (holding the prefix's last frame "
                                 f"{mt['body.baseline.hold_prefix_mse']:.5f})",
                             {"checkpoint": st.main, "recording": f"{rrd}  (view: rerun {rrd})"}))
    return BodyResult(model, by_seq, train, held, st.main, key, st.hit, st.run.run_id, st.metrics, feat)


def curve_figure(path: Path, curve: list[dict]) -> Path:
    return figures.learning_curve(path, [([r["step"] for r in curve], [r["loss"] for r in curve], "epoch")],
                                  "training prediction MSE")
