"""The tools stage's work on a trained body (docs/method.md, "PB"): phases 2 and 3
(tba/model/pb_phases.py), then what they mean: the PB space, what PB explains of the
body's error, the forward model at each tool's PB (`fit`, numbers and arrays only); and the
figure, table and recording that show them (`show`). `check_stored` refuses a stored result
that another config made."""

from __future__ import annotations

import copy
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import numpy as np

from tba import artifacts
from tba.artifacts import ArtifactError
from tba.config import ToolsBody, ToolsPb
from tba.features import readout
from tba.model import pb as pb_analysis
from tba.model import cells, pb_phases, pb_space
from tba.model import show as model_show
from tba.model.mtrnn import MTRNN
from tba.sim import dataset


def stored_meta(cfg, model: MTRNN) -> dict:
    """What a stored tools result was made for, beside its arrays."""
    trained, unseen = pb_phases.tool_names(cfg)
    return {"trained": trained, "unseen": unseen, "select": cfg.babble.select.value,
            "sizes": {"pb": model.sizes.pb, "slow": model.sizes.slow, "io": model.sizes.io}}


@dataclass
class Fitted:
    metrics: dict  # its scores by name, and the selection's shares (the tools stage logs them as pb.NAME)
    arrays: dict  # what the tools stage stores: V (and the tuned body's weights), PB, Cs(0), roles, curve
    phases: pb_phases.Fitted  # every sequence PB was fitted on, with its PB and Cs(0), for `show`


def fit(cfg, body, data: dict) -> Fitted:
    """PB fitted on `body` (the body stage's result; W and b are tuned in place with
    mtrnn.tools_body=tuned) to `data` (tool -> BabbleResult), and what it means."""
    model, ex = body.model, body.features.extractor
    frozen = copy.deepcopy(model)  # the body before phase 2 (which tunes its weights with mtrnn.tools_body=tuned)
    f = pb_phases.fit(cfg, model, ex, data, body.features.data)
    pbv = f.pb.numpy()
    per_tool = cfg.mtrnn.pb_per == ToolsPb.tool
    metrics = {**pb_space.analyse(pbv, f.tool, f.role, f.seq, per_tool),
               **selection_shares(cfg, data)}
    metrics.update(pb_phases.scores(cfg, model, f))
    metrics.update(pb_phases.explained(cfg, frozen, model, f))
    reader = readout.for_extractor(cfg, ex, body.features.arrays)[0]
    metrics.update(pb_phases.forward_fidelity(cfg, model, f, data, reader))
    tuned = ({k: getattr(model, k).detach().numpy() for k in cells.body_weights(model)}
             if cfg.mtrnn.tools_body == ToolsBody.tuned else {})
    arrays = {"V": model.V.detach().numpy(), **tuned, "pb": pbv, "cs0": f.cs0.numpy(), "tool": f.tool,
              "seq": f.seq, "role": f.role, "curve_step": np.array([r["step"] for r in f.curve]),
              "curve_loss": np.array([r["loss"] for r in f.curve])}
    return Fitted(metrics, arrays, f)


def show(output: Callable[[str, str], Path], cfg, model: MTRNN, ex, fitted: Fitted, run_id: str) -> None:
    """The PB space's figure, its variance table and a recording of the body's predictions at
    each sequence's PB, written through output(folder, name)."""
    f, pbv, per_tool = fitted.phases, fitted.arrays["pb"], cfg.mtrnn.pb_per == ToolsPb.tool
    coords, _, explained = pb_analysis.pca(pbv)
    centroids = {t: s["centroid"] for t, s in pb_analysis.per_tool(coords, f.tool).items()}
    title = f"PB space (PCA {100 * explained.sum():.0f} % of variance), select={cfg.babble.select.value}"
    pb_space.scatter_figure(output("figures", "pb_pca.png"), coords, f.tool, f.role, centroids, title)
    artifacts.write_text(output("tables", "pb_variance.md"), pb_space.variance_table(pbv, f.tool, f.role, per_tool))
    model_show.predictions(output("recordings", "tools.rrd"), model, ex, f.x, f.cs0, cfg.mtrnn.record_sequences,
                          run_id, f.pb, "tools")


def selection_shares(cfg, data: dict) -> dict[str, float]:
    """The share of each tool's sequences babble.select keeps."""
    return {f"selected_fraction.{t}": len(dataset.selected(r.arrays, cfg.babble)) / r.arrays["joints"].shape[0]
            for t, r in data.items()}


def check_stored(path: Path, meta: dict, cfg, model: MTRNN) -> None:
    """A cache entry must hold what this config asks for; refuse a mismatch by name."""
    for k, v in stored_meta(cfg, model).items():
        if meta.get(k) != v:
            raise ArtifactError(f"tools cache entry {path} holds {k}={meta.get(k)!r} but the config asks for {v!r}: "
                                f"delete {path.parent} and rerun")
