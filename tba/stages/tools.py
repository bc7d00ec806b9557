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

import copy
from dataclasses import dataclass
from pathlib import Path
from typing import Optional

import numpy as np
import torch

from tba import artifacts, cache, tracking
from tba.artifacts import ArtifactError, load_arrays
from tba.config import ToolsBody, ToolsPb, keyed, select
from tba.features import readout
from tba.model import pb as pb_analysis
from tba.model import pb_phases, pb_space
from tba.model import show as model_show
from tba.model.mtrnn import MTRNN
from tba.sim import dataset
from tba.stages import babble as babble_stage
from tba.stages import body as body_stage
from tba.stages import data as datasets
from tba.stages import graph, runner
from tba.validate import validate

STAGE = "tools"
VERSION = 2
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
    body: "body_stage.BodyResult"  # model and extractor
    data: dict  # tool -> BabbleResult

    @property
    def model(self) -> MTRNN:
        return self.body.model


tool_names = pb_phases.tool_names


def cache_key(cfg) -> str:
    def compute():
        trained, unseen = tool_names(cfg)
        data = [(t, babble_stage.cache_key(datasets.tool_cfg(cfg, t, "mtrnn.pb_tools"))) for t in trained + unseen]
        return cache.key(STAGE, VERSION, select(cfg, KEY), [("body", body_stage.cache_key(cfg))] + data, [__name__])

    return graph.memo(STAGE, cfg, compute)


def _fit(cfg, st: runner.Stage, body, data: dict) -> dict:
    model, ex = body.model, body.features.extractor
    frozen = copy.deepcopy(model)  # the body before phase 2 (which tunes W and b with mtrnn.tools_body=tuned)
    f = pb_phases.fit(cfg, model, ex, data, body.features.data)
    pbv = f.pb.numpy()
    per_tool = cfg.mtrnn.pb_per == ToolsPb.tool
    metrics = {**pb_space.analyse(pbv, f.tool, f.role, f.seq, per_tool),
               **selection_shares(cfg, data)}
    metrics.update(pb_phases.scores(cfg, model, f))
    metrics.update(pb_phases.explained(cfg, frozen, model, f))
    metrics.update(pb_phases.forward_fidelity(cfg, model, f, data, readout.for_extractor(cfg, ex, body.features.arrays)[0]))
    st.save_metrics(metrics)
    coords, _, explained = pb_analysis.pca(pbv)
    centroids = {t: s["centroid"] for t, s in pb_analysis.per_tool(coords, f.tool).items()}
    pb_space.scatter_figure(st.output("figures", "pb_pca.png"), coords, f.tool, f.role, centroids,
                            f"PB space (PCA {100 * explained.sum():.0f} % of variance), select={cfg.babble.select.value}")
    artifacts.write_text(st.output("tables", "pb_variance.md"), pb_space.variance_table(pbv, f.tool, f.role, per_tool))
    model_show.predictions(st.output("recordings", "tools.rrd"), model, ex, f.x, f.cs0, cfg.mtrnn.record_sequences,
                          st.run.run_id, f.pb, "tools")
    tuned = ({k: getattr(model, k).detach().numpy() for k in ("W", "b")}
             if cfg.mtrnn.tools_body == ToolsBody.tuned else {})
    return {"V": model.V.detach().numpy(), **tuned, "pb": pbv, "cs0": f.cs0.numpy(), "tool": f.tool, "seq": f.seq,
            "role": f.role, "curve_step": np.array([r["step"] for r in f.curve]),
            "curve_loss": np.array([r["loss"] for r in f.curve])}


def selection_shares(cfg, data: dict) -> dict[str, float]:
    """The share of each tool's sequences babble.select keeps."""
    return {f"pb.selected_fraction.{t}": len(dataset.selected(r.arrays, cfg.babble)) / r.arrays["joints"].shape[0]
            for t, r in data.items()}


def _check_stored(path: Path, meta: dict, cfg, model: MTRNN) -> None:
    """A cache entry must hold what this config asks for; refuse a mismatch by name."""
    trained, unseen = tool_names(cfg)
    asked = {"trained": trained, "unseen": unseen, "select": cfg.babble.select.value,
             "sizes": {"pb": model.sizes.pb, "slow": model.sizes.slow, "io": model.sizes.io}}
    for k, v in asked.items():
        if meta.get(k) != v:
            raise ArtifactError(f"tools cache entry {path} holds {k}={meta.get(k)!r} but the config asks for {v!r}: "
                                f"delete {path.parent} and rerun")


@graph.invocation
def run(cfg, quiet: bool = False, parent: Optional[str] = None) -> ToolsResult:
    validate(cfg)
    key = cache_key(cfg)
    trained, unseen = tool_names(cfg)
    with runner.begin(cfg, STAGE, key, "tools.npz", run_name="tools", parent=parent) as st:
        pid = st.run.run_id
        body = (body_stage.load(cfg) if st.hit else None) or body_stage.run(cfg, quiet=True, parent=pid)
        data = {**{t: r for t, r in body.features.data.items() if t in trained + unseen},
                **datasets.load_data(cfg, [t for t in trained + unseen if t not in body.features.data],
                                           pid, "mtrnn.pb_tools")}
        if st.hit:
            arrays, meta = load_arrays(st.main, what="tools result")
            _check_stored(st.main, meta, cfg, body.model)
        else:
            arrays = _fit(cfg, st, body, data)
            meta = {"format": FORMAT, "version": VERSION, "trained": trained, "unseen": unseen,
                    "select": cfg.babble.select.value, "cache_key": key,
                    "sizes": {"pb": body.model.sizes.pb, "slow": body.model.sizes.slow, "io": body.model.sizes.io}}
            artifacts.save_arrays(st.main, arrays, meta)
        with torch.no_grad():  # W and b too where the tools phase tuned them
            for k in ("V", "W", "b"):
                if k in arrays:
                    getattr(body.model, k).copy_(torch.from_numpy(arrays[k]))
        if not (st.outputs / "tables" / "pb.csv").exists():  # entries made before the table existed lack it
            artifacts.write_text(st.output("tables", "pb.csv"), pb_space.pb_table(arrays).to_csv(index=False))
        st.publish()
        tracking.log_curve(st.run, [{"step": s, "loss": v} for s, v in zip(arrays["curve_step"], arrays["curve_loss"])],
                           "pb.curve", ("loss",))
    result = ToolsResult(arrays["pb"], arrays["cs0"], arrays["tool"], arrays["seq"], arrays["role"], arrays["V"],
                         st.main, key, st.hit, st.run.run_id, st.metrics, body, data)
    if not quiet:
        m = st.metrics
        print(runner.summary(st, f"tools: PB of {', '.join(trained)} trained, {', '.join(unseen) or 'none'} recognised; "
                                 f"PB silhouette by tool {m.get('pb.silhouette', float('nan')):.3f} (trained sequences "
                                 f"{m.get('pb.silhouette.trained', float('nan')):.3f}, held out "
                                 f"{m.get('pb.silhouette.heldout', float('nan')):.3f})\n"
                                 + pb_space.variance_table(result.pb, result.tool, result.role,
                                                           cfg.mtrnn.pb_per == ToolsPb.tool).rstrip()
                                 + "\nforward model at the tool's PB, final object where it moved (object stays): "
                                 + ", ".join(f"{r} {m[f'pb.fidelity.{r}.final_px']:.2f} px "
                                             f"({m[f'pb.fidelity.{r}.baseline.start_px']:.2f})"
                                             for r in ("heldout", "unseen") if f"pb.fidelity.{r}.final_px" in m),
                             {"PB values": st.main, "figure": st.outputs / "figures" / "pb_pca.png"}))
    return result
