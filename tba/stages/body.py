"""Stage `body`: the MTRNN body model learnt from bare-hand babbling (docs/method.md, "Body model").

Reads the features and the body's bare-hand babbling (its own motions with
mtrnn.body_motions=own, which no tool's data set shares), and trains W, b and every training
sequence's Cs(0) by BPTT on the training sequences of the one split (within mtrnn.body_select).
Held-out scores (tba/model/body_scores.py): the closed loop after a prefix of
mtrnn.prefix_steps steps (`body.heldout_mse`) beside holding the prefix's last frame, and the
forward model on held-out motions, joints given, in feature error and pixels.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Optional

import numpy as np

from tba import tracking
from tba.config import BodyMotions, Motions, select
from tba.features import readout
from tba.model import body_training, cells, checkpoint
from tba.model import show as model_show
from tba.model.mtrnn import MTRNN, Sizes
from tba.schema import keyed
from tba.stages import data as datasets
from tba.stages import graph
from tba.stages.entry import Entry
from tba.stages.stage import Stage

STAGE = "body"
VERSION = 2
MAIN = "body.npz"
# the MLflow metrics of its run, by tool only in the run's metrics.csv (tracking.headline)
HEADLINE = ("body.*",)
KEY = keyed(STAGE)  # the settings declared key="body" in tba/config.py


@dataclass
class BodyResult:
    """The body stage's result: a fitted body as stored, with what it was made from."""
    model: MTRNN
    cs0: np.ndarray  # (len(train), slow) learnt Cs(0) of the training sequences
    train: np.ndarray  # babbling indices of the body's data set trained on
    heldout: np.ndarray  # ... held out (selected ones)
    path: Path
    cache_key: str
    cache_hit: bool
    run_id: Optional[str]
    metrics: dict
    features: object  # the features stage's FeaturesResult
    data: object  # the BabbleResult of the bare-hand babbling it learnt from
    curve: list = field(default_factory=list)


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


def inputs(cfg) -> dict:
    return {"features": ("features", cfg), "bare": ("babble", data_cfg(cfg))}


def selection(cfg):
    """The babbling selection the body learns within: babble's, with mtrnn.body_select's rule."""
    def make():
        b = cfg.babble.copy()
        b.select = cfg.mtrnn.body_select
        return b

    return graph.memo("body_selection", cfg, make)


def payload(cfg) -> dict:
    payload = select(cfg, KEY)
    # the selection the body learns within (mtrnn.body_select) stands where babble.select
    # stood before mtrnn.body_select existed: bodies made then keep their keys
    payload["babble"]["select"] = selection(cfg).select
    return payload


def _bare(cfg, ins):
    """The bare-hand babbling the body learns from: the tools' set (shared), or its own."""
    return ins["features"].data["bare"] if cfg.mtrnn.body_motions == BodyMotions.shared else ins["bare"]


def compute(cfg, st: Entry, ins) -> None:
    feat = ins["features"]
    reader, _ = readout.for_extractor(cfg, feat.extractor, feat.arrays)
    b = body_training.fit_body(cfg, feat.extractor, _bare(cfg, ins).arrays, selection(cfg), reader)
    st.save_metrics({f"body.{k}": v for k, v in b.metrics.items()})  # the run's namespace
    model_show.body_fit(st.output, b, feat.extractor, cfg.mtrnn.record_sequences, st.run.run_id)
    checkpoint.save(st.main, b.model, {"cs0": b.cs0.numpy(), "train": b.train, "heldout": b.held},
                    {"cache_key": st.key, "curve": b.curve})


def load(cfg, st: Entry, ins) -> BodyResult:
    model = cells.build(Sizes.from_config(cfg))
    arrays, meta = checkpoint.load(st.main, model)
    return BodyResult(model, arrays["cs0"], arrays["train"], arrays["heldout"], st.main, st.key,
                                    st.hit, st.run_id, st.metrics, ins["features"], _bare(cfg, ins), meta["curve"])


def tool(cfg) -> str:
    return "bare"


def run_name(cfg) -> str:
    return STAGE


def log(cfg, st: Entry, r: BodyResult) -> None:
    tracking.log_curve(st.run, r.curve, "body.curve", ("loss",))
    tracking.log_torch_model(st.run, r.model, "body")  # mlflow.pytorch.load_model("runs:/RUN_ID/body")


def summary(cfg, r: BodyResult, st: Entry) -> tuple[str, dict]:
    mt, rrd, s = st.metrics, st.outputs / "recordings" / "body.rrd", r.model.sizes
    cell = f"MTRNN {s.n} nodes" if s.cell == "mtrnn" else f"{s.cell.upper()} {s.fast} units"
    return (f"body: {cell} + {s.pb} PB on {len(r.train)} bare-hand sequences\n"
            f"  held out, closed loop after a {cfg.mtrnn.prefix_steps}-step prefix: mse {mt['body.heldout_mse']:.5f}\n"
            f"    (hold the prefix's last frame {mt['body.baseline.hold_prefix_mse']:.5f}, "
            f"mean sequence {mt['body.baseline.mean_sequence_mse']:.5f})\n"
            f"  held-out motions, joints given: final object {mt['body.fidelity.final_px']:.2f} px\n"
            f"    (object stays {mt['body.fidelity.baseline.start_px']:.2f}, true final frame read "
            f"{mt['body.fidelity.readout_px']:.2f})\n"
            f"  ... feature mse {mt['body.fidelity.feature_mse']:.5f} (Cs(0) at the mean "
            f"{mt['body.fidelity.cs0_mean.feature_mse']:.5f},\n"
            f"    mean sequence {mt['body.fidelity.baseline.mean_sequence_mse']:.5f})",
            {"checkpoint": st.main, "recording": f"{rrd}  (view: rerun {rrd})"})


SPEC = Stage(STAGE, VERSION, MAIN, inputs=inputs, compute=compute, load=load,
             summary=summary, headline=HEADLINE, payload=payload, log=log, tool=tool, run_name=run_name)
