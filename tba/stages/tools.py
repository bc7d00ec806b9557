"""Stage `tools`: PB values bend the frozen body model to each tool (docs/method.md, "PB").

Phase 2: with W and b frozen (bit-identical afterwards, checked), learn the PB weights V
and each training sequence's PB vector (and Cs(0) with mtrnn.tools_cs0=learn) on the
training sequences of mtrnn.pb_tools. Phase 3, recognition, with every weight fixed: the
PB of the trained tools' held-out sequences and of every sequence of mtrnn.recognize_tools.
Logs the PB space (PCA scatter by tool, centroids, per-tool variance table, silhouette of
PB by tool on training, held-out and all sequences), what PB is asked to explain (the body's
error split into tool, motion and rest, before and after PB) and a Rerun recording of predictions.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Optional

import numpy as np
import torch

from tba import artifacts, tracking
from tba.artifacts import load_arrays
from tba.config import ToolsPb
from tba.model import cells, pb_phases, pb_space, tools_fit
from tba.model.mtrnn import MTRNN
from tba.schema import keyed
from tba.stages import data as datasets
from tba.stages.entry import Entry
from tba.stages.stage import Stage

STAGE = "tools"
VERSION = 2
MAIN = "tools.npz"
# the MLflow metrics of its run, by tool only in the run's metrics.csv (tracking.headline)
HEADLINE = ("pb.*",)
FORMAT = "tba.tools"
KEY = keyed(STAGE)  # the settings declared key="tools" in tba/config.py


@dataclass
class ToolsResult:
    pb: np.ndarray  # (N, pb) one PB vector per sequence
    cs0: np.ndarray  # (N, slow) its Cs(0)
    tool: np.ndarray  # (N,) tool name of each sequence
    seq: np.ndarray  # (N,) its index in the tool's babbling data set
    role: np.ndarray  # (N,) "train" | "heldout" | "unseen"
    V: np.ndarray  # PB weights
    path: Path
    cache_key: str
    cache_hit: bool
    run_id: Optional[str]
    metrics: dict
    body: object  # the body stage's BodyResult: model and extractor
    data: dict  # tool -> BabbleResult
    curve: list  # [{"step", "loss"}]: the tools phase's learning curve

    @property
    def model(self) -> MTRNN:
        return self.body.model


tool_names = pb_phases.tool_names


def inputs(cfg) -> dict:
    trained, unseen = tool_names(cfg)
    return {"body": ("body", cfg),
            **{t: ("babble", datasets.tool_cfg(cfg, t, "mtrnn.pb_tools")) for t in trained + unseen}}


def _data(cfg, ins) -> dict:
    """Each PB tool's babbling: the features' where they read it, else its own."""
    feat = ins["body"].features.data
    return {t: feat[t] if t in feat else ins[t] for t in sum(tool_names(cfg), [])}


def compute(cfg, st: Entry, ins) -> None:
    body = ins["body"]
    fitted = tools_fit.fit(cfg, body, _data(cfg, ins))
    tools_fit.show(st.output, cfg, body.model, body.features.extractor, fitted, st.run.run_id)
    metrics, arrays = fitted.metrics, fitted.arrays
    st.save_metrics({f"pb.{k}": v for k, v in metrics.items()})  # the run's namespace
    meta = {"format": FORMAT, "version": VERSION, "cache_key": st.key, **tools_fit.stored_meta(cfg, body.model)}
    artifacts.write_text(st.output("tables", "pb.csv"), pb_space.pb_table(arrays).to_csv(index=False))
    artifacts.save_arrays(st.main, arrays, meta)


def load(cfg, st: Entry, ins) -> ToolsResult:
    body = ins["body"]
    arrays, meta = load_arrays(st.main, what="tools result")
    tools_fit.check_stored(st.main, meta, cfg, body.model)
    with torch.no_grad():  # the body's weights too where the tools phase tuned them
        for k in ("V", *cells.body_weights(body.model)):
            if k in arrays:
                getattr(body.model, k).copy_(torch.from_numpy(arrays[k]))
    return ToolsResult(arrays["pb"], arrays["cs0"], arrays["tool"], arrays["seq"], arrays["role"], arrays["V"],
                       st.main, st.key, st.hit, st.run_id, st.metrics, body, _data(cfg, ins),
                       [{"step": s, "loss": v} for s, v in zip(arrays["curve_step"], arrays["curve_loss"])])


def log(cfg, st: Entry, r: ToolsResult) -> None:
    tracking.log_curve(st.run, r.curve, "pb.curve", ("loss",))
    # the body PB bends (its V, and its weights where the tools phase tuned them): beside the PB
    # values of tables/pb.csv, mlflow.pytorch.load_model("runs:/RUN_ID/body") gives the model they drive
    tracking.log_torch_model(st.run, r.model, "body")


def summary(cfg, r: ToolsResult, st: Entry) -> tuple[str, dict]:
    m, (trained, unseen) = st.metrics, tool_names(cfg)
    return (f"tools: PB of {', '.join(trained)} trained, {', '.join(unseen) or 'none'} recognised; PB silhouette by "
            f"tool {m.get('pb.silhouette', float('nan')):.3f} (trained sequences "
            f"{m.get('pb.silhouette.trained', float('nan')):.3f}, held out "
            f"{m.get('pb.silhouette.heldout', float('nan')):.3f})\n"
            + pb_space.variance_table(r.pb, r.tool, r.role, cfg.mtrnn.pb_per == ToolsPb.tool).rstrip()
            + "\nforward model at the tool's PB, final object where it moved (object stays): "
            + ", ".join(f"{g} {m[f'pb.fidelity.{g}.final_px']:.2f} px ({m[f'pb.fidelity.{g}.baseline.start_px']:.2f})"
                        for g in ("heldout", "unseen") if f"pb.fidelity.{g}.final_px" in m),
            {"PB values": st.main, "figure": st.outputs / "figures" / "pb_pca.png"})


SPEC = Stage(STAGE, VERSION, MAIN, inputs=inputs, compute=compute, load=load,
             summary=summary, headline=HEADLINE, log=log)
