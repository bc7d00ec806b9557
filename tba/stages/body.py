"""Stage `body`: the MTRNN body model learnt from bare-hand babbling (docs/method.md, "Body model").

Runs or reuses the features stage and the body's bare-hand babbling (its own motions with
mtrnn.body_motions=own, which no tool's data set shares), and trains W, b and every training
sequence's Cs(0) by BPTT on the training sequences of the one split (within mtrnn.body_select).
Held-out scores (tba/model/body_scores.py): the closed loop after a prefix of
mtrnn.prefix_steps steps (`body.heldout_mse`) beside holding the prefix's last frame, and the
forward model on held-out motions, joints given, in feature error and pixels.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Optional

import numpy as np

from tba import cache, figures, tracking
from tba.config import BodyMotions, Motions, keyed, select
from tba.features import readout
from tba.model import body_training, checkpoint
from tba.model import show as model_show
from tba.model.mtrnn import MTRNN, Sizes
from tba.stages import babble as babble_stage
from tba.stages import data as datasets
from tba.stages import features as features_stage
from tba.stages import graph, runner
from tba.validate import validate

STAGE = "body"
VERSION = 2
KEY = keyed(STAGE)  # the settings declared key="body" in tba/config.py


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
    def make():
        c = datasets.tool_cfg(cfg, "bare").copy()
        if cfg.mtrnn.body_motions == BodyMotions.own:
            c.babble.motions = Motions.body
            if cfg.mtrnn.body_sequences is not None:
                c.babble.sequences_per_pose = cfg.mtrnn.body_sequences // len(cfg.babble.initial_poses)
        return c

    return graph.memo("body_data_cfg", cfg, make)


def upstream(cfg) -> list[tuple[str, str]]:
    return [("features", features_stage.cache_key(cfg)), ("bare", babble_stage.cache_key(data_cfg(cfg)))]


def selection(cfg):
    """The babbling selection the body learns within: babble's, with mtrnn.body_select's rule."""
    def make():
        b = cfg.babble.copy()
        b.select = cfg.mtrnn.body_select
        return b

    return graph.memo("body_selection", cfg, make)


def cache_key(cfg) -> str:
    def compute():
        payload = select(cfg, KEY)
        # the selection the body learns within (mtrnn.body_select) stands where babble.select
        # stood before mtrnn.body_select existed: bodies made then keep their keys
        payload["babble"]["select"] = selection(cfg).select
        return cache.key(STAGE, VERSION, payload, upstream(cfg), [__name__])

    return graph.memo(STAGE, cfg, compute)


def _train(cfg, st: runner.Stage, feat, bare: dict) -> body_training.BodyFit:
    reader, _ = readout.for_extractor(cfg, feat.extractor, feat.arrays)
    b = body_training.fit_body(cfg, feat.extractor, bare, selection(cfg), reader)
    st.save_metrics(b.metrics)
    figures.learning_curve(st.output("figures", "body_learning_curve.png"),
                           [([r["step"] for r in b.curve], [r["loss"] for r in b.curve], "epoch")],
                           "training prediction MSE")
    model_show.predictions(st.output("recordings", "body.rrd"), b.model, feat.extractor, b.held_x, b.held_cs0,
                          cfg.mtrnn.record_sequences, st.run.run_id)
    return b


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


@graph.invocation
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
            b = _train(cfg, st, feat, bare.arrays)
            model, cs0, train, held, curve = b.model, b.cs0.numpy(), b.train, b.held, b.curve
            checkpoint.save(st.main, model, {"cs0": cs0, "train": train, "heldout": held},
                            {"cache_key": key, "curve": curve})
        st.publish()
        tracking.log_curve(st.run, curve, "body.curve", ("loss",))
    if not quiet:
        mt = st.metrics
        rrd = st.outputs / "recordings" / "body.rrd"
        print(runner.summary(st, f"body: MTRNN {model.sizes.n} nodes + {model.sizes.pb} PB on {len(train)} bare-hand "
                                 f"sequences\n"
                                 f"  held out, closed loop after a {cfg.mtrnn.prefix_steps}-step prefix: mse "
                                 f"{mt['body.heldout_mse']:.5f}\n"
                                 f"    (hold the prefix's last frame {mt['body.baseline.hold_prefix_mse']:.5f}, "
                                 f"mean sequence {mt['body.baseline.mean_sequence_mse']:.5f})\n"
                                 f"  held-out motions, joints given: final object {mt['body.fidelity.final_px']:.2f} px\n"
                                 f"    (object stays {mt['body.fidelity.baseline.start_px']:.2f}, true final frame read "
                                 f"{mt['body.fidelity.readout_px']:.2f})\n"
                                 f"  ... feature mse {mt['body.fidelity.feature_mse']:.5f} (Cs(0) at the mean "
                                 f"{mt['body.fidelity.cs0_mean.feature_mse']:.5f},\n"
                                 f"    mean sequence {mt['body.fidelity.baseline.mean_sequence_mse']:.5f})",
                             {"checkpoint": st.main, "recording": f"{rrd}  (view: rerun {rrd})"}))
    return BodyResult(model, cs0, train, held, st.main, key, st.hit, st.run.run_id, st.metrics, feat, bare)
