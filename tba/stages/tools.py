"""Stage `tools`: PB values bend the frozen body model to each tool (docs/method.md, "PB").

Phase 2: with W and b frozen (bit-identical afterwards, checked), learn the PB weights V
and each training sequence's PB vector (and Cs(0) with mtrnn.tools_cs0=learn) on the
training sequences of mtrnn.pb_tools. Phase 3, recognition, with every weight fixed: the
PB of the trained tools' held-out sequences and of every sequence of mtrnn.recognize_tools.
Logs the PB space (PCA scatter by tool, centroids, per-tool variance table, silhouette of
PB by tool on training, held-out and all sequences) and a Rerun recording of predictions.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Optional

import numpy as np
import torch

from tba import artifacts, cache, figures, recording, tracking
from tba.artifacts import ArtifactError, load_arrays
from tba.config import ConfigError, ToolsCs0, select
from tba.model import fit, recognition, teacher
from tba.model import pb as pb_analysis
from tba.model.mtrnn import MTRNN
from tba.sim import dataset
from tba.sim.dataset import partition
from tba.stages import babble as babble_stage
from tba.stages import body as body_stage
from tba.stages import features as features_stage
from tba.stages import runner
from tba.validate import validate

STAGE = "tools"
VERSION = 2
FORMAT = "tba.tools"
KEY = ["mtrnn.pb_epochs", "mtrnn.pb_lr", "mtrnn.tools_cs0", "mtrnn.recognition_epochs", "mtrnn.feedback",
       "mtrnn.feedback_features", "mtrnn.joint_weight", "mtrnn.prefix_steps", "mtrnn.seed", "mtrnn.pb_tools", "mtrnn.recognize_tools", "babble.select", "babble.select_min_px", "split"]
CODE = ["tba.model.mtrnn", "tba.model.fit", "tba.model.recognition", "tba.model.teacher", "tba.model.pb",
        "tba.sim.dataset"]
ROLES = ("train", "heldout", "unseen")  # PB trained; recognised on a trained tool's held-out sequence; unseen tool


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


def tool_names(cfg) -> tuple[list[str], list[str]]:
    trained = list(cfg.mtrnn.pb_tools)
    return trained, [t for t in cfg.mtrnn.recognize_tools if t not in trained]


def cache_key(cfg) -> str:
    trained, unseen = tool_names(cfg)
    data = [(t, babble_stage.cache_key(features_stage.tool_cfg(cfg, t, "mtrnn.pb_tools"))) for t in trained + unseen]
    return cache.key(STAGE, VERSION, select(cfg, KEY), [("body", body_stage.cache_key(cfg))] + data, CODE)


def rows(cfg, data: dict) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(tool, seq, role) of every sequence the stage fits: trained tools' training then
    held-out sequences (of the one split, within the selection), then every selected
    sequence of each unseen tool, in the config's tool order."""
    trained, unseen = tool_names(cfg)
    tool, seq, role = [], [], []
    for t in trained:
        tr, he = partition(data[t].arrays, cfg.split, cfg.babble)
        for idx, r in ((tr, "train"), (he, "heldout")):
            tool += [t] * len(idx)
            seq += list(idx)
            role += [r] * len(idx)
    for t in unseen:
        tr, he = partition(data[t].arrays, cfg.split, cfg.babble)
        idx = np.union1d(tr, he)
        tool += [t] * len(idx)
        seq += list(idx)
        role += ["unseen"] * len(idx)
    return np.array(tool), np.array(seq, np.int64), np.array(role)


def _cs0_plan(cfg, model: MTRNN, ex, data: dict, tool: np.ndarray, seq: np.ndarray, role: np.ndarray,
              x: torch.Tensor) -> dict:
    """How each row gets its Cs(0) under mtrnn.tools_cs0, as keyword arguments of the fits:
    shared: rows of one motion (the same babbling index: the same seed moves the arm alike
    with every tool) share one Cs(0); body: each row keeps the Cs(0) the frozen body recognises
    on the bare-hand sequence of its motion; learn: each row has its own."""
    m = cfg.mtrnn
    if m.tools_cs0 == ToolsCs0.shared:
        return {"motions": torch.from_numpy(seq)}
    if m.tools_cs0 == ToolsCs0.body:
        bare = data["bare"].arrays  # the tools' bare-hand set, from the features stage
        twins = np.unique(seq)
        r = recognition.recognise(model, teacher.make(ex, bare, twins), m.recognition_epochs, m.pb_lr,
                                  fit.training_feedback(m, model.sizes),
                                  with_pb=False, label="tools: bare-hand twins' Cs(0)")
        return {"cs0": r.cs0[torch.from_numpy(np.searchsorted(twins, seq))]}
    return {}


def _rows(kw: dict, sel: np.ndarray) -> dict:
    """The Cs(0) plan of the rows `sel`."""
    return {k: v[torch.from_numpy(sel)] for k, v in kw.items()}


def _fit(cfg, st: runner.Stage, body, data: dict) -> dict:
    m = cfg.mtrnn
    model, ex = body.model, body.features.extractor
    tool, seq, role = rows(cfg, data)
    if not (role == "train").any():
        raise ConfigError(f"babble.select={cfg.babble.select.value} leaves no training sequence of "
                          f"mtrnn.pb_tools={list(m.pb_tools)} to train PB on")
    x = torch.cat([teacher.make(ex, data[t].arrays, seq[tool == t]) for t in dict.fromkeys(tool)])  # (N, T, io)
    plan = _cs0_plan(cfg, model, ex, body.features.data, tool, seq, role, x)
    before = {k: getattr(model, k).detach().clone() for k in ("W", "b")}
    with torch.no_grad():  # small random PB weights: zero V would give PB no gradient
        model.V.normal_(0.0, 0.1, generator=torch.Generator().manual_seed(m.seed))
    tr = role == "train"
    # phase 2: V, the training rows' PB and (unless given) their Cs(0)
    train_plan = _rows(plan, tr)
    if "cs0" in train_plan:
        cs0_table, index = train_plan["cs0"].clone(), None
    elif "motions" in train_plan:
        ids, index = torch.unique(train_plan["motions"], return_inverse=True)
        cs0_table = torch.zeros(len(ids), model.sizes.slow)
    else:
        cs0_table, index = torch.zeros(int(tr.sum()), model.sizes.slow), None
    pb_train = torch.zeros(int(tr.sum()), model.sizes.pb)
    curve = fit.fit(model, x[tr], cs0_table, pb_train, [model.V, pb_train] + ([] if "cs0" in train_plan else [cs0_table]),
                    fit.training_feedback(m, model.sizes), m.pb_epochs, m.pb_lr, label="tools: PB", cs0_index=index,
                    weights=fit.loss_weights(m, model.sizes))
    cs0 = torch.zeros(len(x), model.sizes.slow)
    pbv = torch.zeros(len(x), model.sizes.pb)
    cs0[tr] = (cs0_table if index is None else cs0_table[index]).detach()
    pbv[tr] = pb_train.detach()
    # phase 3: recognition, every weight fixed. Held-out sequences of the trained tools
    # share Cs(0) by motion among themselves (shared); an unseen tool's sequence takes its
    # motion's Cs(0) from the trained tools where they have one
    motion_cs0 = {int(k): c for k, c in zip(seq[tr], cs0[tr])}
    held = role == "heldout"
    groups = [(held, _rows(plan, held))]
    if "motions" in plan:  # unseen: their motion's Cs(0) from the trained tools, else their own
        known = (role == "unseen") & np.isin(seq, list(motion_cs0) + list(seq[held]))
        groups += [(known, None), ((role == "unseen") & ~known, {})]
    else:
        groups += [(role == "unseen", _rows(plan, role == "unseen"))]
    for sel, kw in groups:
        if not sel.any():
            continue
        if kw is None:
            kw = {"cs0": torch.stack([motion_cs0[int(k)] for k in seq[sel]])}
        r = recognition.recognise(model, x[sel], m.recognition_epochs, m.pb_lr, fit.training_feedback(m, model.sizes),
                                  label="tools: recognition", **kw)
        cs0[sel], pbv[sel] = r.cs0, r.pb
        if sel is held:
            motion_cs0.update({int(k): c for k, c in zip(seq[sel], r.cs0)})
    for k, v in before.items():
        if not torch.equal(v, getattr(model, k)):
            raise RuntimeError(f"the tools phase changed body weight {k}: it must stay frozen")
    metrics = {**analyse(pbv.numpy(), tool, role, seq), **selection_shares(cfg, data)}
    metrics["pb.train_mse"] = fit.mse(model, x[tr], cs0[tr], pbv[tr], 0.0)
    for r_name in ("heldout", "unseen"):
        sel = torch.from_numpy(role == r_name)
        if sel.any():
            metrics[f"pb.recognition_mse.{r_name}"] = fit.mse(model, x[sel], cs0[sel], pbv[sel], 0.0)
    if held.any():
        # honest: PB (and Cs(0)) from a prefix, the rest closed loop
        metrics["pb.heldout_mse"], _ = recognition.prefix_scores(
            model, x[held], m.recognition_epochs, m.pb_lr, fit.training_feedback(m, model.sizes), m.prefix_steps,
            **_rows(plan, held))
        metrics.update(pb_ablation(cfg, model, x, plan, pbv, cs0, tool, role))
    st.save_metrics(metrics)
    _figures(st, cfg, model, ex, x, cs0, pbv, tool, role)
    return {"V": model.V.detach().numpy(), "pb": pbv.numpy(), "cs0": cs0.numpy(), "tool": tool, "seq": seq,
            "role": role, "curve_step": np.array([r["step"] for r in curve]),
            "curve_loss": np.array([r["loss"] for r in curve])}


def pb_ablation(cfg, model: MTRNN, x: torch.Tensor, plan: dict, pbv: torch.Tensor, cs0: torch.Tensor,
                tool: np.ndarray, role: np.ndarray) -> dict[str, float]:
    """Closed-loop error on the trained tools' held-out sequences with each sequence's own
    recognised PB, with its tool's mean training PB, and with no PB (Cs(0) recognised anew
    for each, PB fixed): PB that carries the tool makes these rise in that order."""
    m = cfg.mtrnn
    held = role == "heldout"
    out = {"pb.heldout_mse.per_sequence_pb": fit.mse(model, x[held], cs0[held], pbv[held], 1.0)}
    centroid = {t: pbv[(tool == t) & (role == "train")].mean(0) for t in dict.fromkeys(tool[held])}
    for name, fixed in (("per_tool_pb", torch.stack([centroid[t] for t in tool[held]])),
                        ("no_pb", torch.zeros(int(held.sum()), model.sizes.pb))):
        r = recognition.recognise(model, x[held], m.recognition_epochs, m.pb_lr, fit.training_feedback(m, model.sizes),
                                  pb=fixed,
                                  label=f"tools: Cs(0) with {name}", **_rows(plan, held))
        out[f"pb.heldout_mse.{name}"] = fit.mse(model, x[held], r.cs0, fixed, 1.0)
    return out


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


def run(cfg, quiet: bool = False, parent: Optional[str] = None) -> ToolsResult:
    validate(cfg)
    key = cache_key(cfg)
    trained, unseen = tool_names(cfg)
    with runner.begin(cfg, STAGE, key, "tools.npz", run_name="tools", parent=parent) as st:
        pid = st.run.run_id
        body = (body_stage.load(cfg) if st.hit else None) or body_stage.run(cfg, quiet=True, parent=pid)
        data = {**{t: r for t, r in body.features.data.items() if t in trained + unseen},
                **features_stage.load_data(cfg, [t for t in trained + unseen if t not in body.features.data],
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
        with torch.no_grad():
            body.model.V.copy_(torch.from_numpy(arrays["V"]))
        if not (st.outputs / "tables" / "pb.csv").exists():  # entries made before the table existed lack it
            artifacts.write_text(st.output("tables", "pb.csv"), pb_table(arrays).to_csv(index=False))
        st.publish()
        tracking.log_curve(st.run, [{"step": s, "loss": v} for s, v in zip(arrays["curve_step"], arrays["curve_loss"])],
                           "pb.curve", ("loss",))
    result = ToolsResult(arrays["pb"], arrays["cs0"], arrays["tool"], arrays["seq"], arrays["role"], arrays["V"],
                         st.main, key, st.hit, st.run.run_id, st.metrics, body, data)
    if not quiet:
        m = st.metrics
        print(runner.summary(st, f"tools: PB of {', '.join(trained)} trained, {', '.join(unseen) or 'none'} recognised; "
                                 f"PB silhouette by tool {m['pb.silhouette']:.3f} (trained sequences "
                                 f"{m.get('pb.silhouette.trained', float('nan')):.3f}, held out "
                                 f"{m.get('pb.silhouette.heldout', float('nan')):.3f})\n"
                                 + variance_table(result.pb, result.tool, result.role).rstrip(),
                             {"PB values": st.main, "figure": st.outputs / "figures" / "pb_pca.png"}))
    return result


def analyse(pb_values: np.ndarray, tool: np.ndarray, role: np.ndarray, seq: np.ndarray) -> dict:
    """Silhouette of PB by tool over all sequences and per role; the same-motion PB distance
    between tools against the distance between motions; per-tool variance; the unseen
    tools' centroids' distances to the trained tools'."""
    m = {"pb.silhouette": pb_analysis.silhouette(pb_values, tool)}
    for r in ("train", "heldout"):
        sel = role == r
        name = "trained" if r == "train" else r
        if len(set(tool[sel])) > 1:
            m[f"pb.silhouette.{name}"] = pb_analysis.silhouette(pb_values[sel], tool[sel])
            same, between = pb_analysis.motion_distances(pb_values[sel], tool[sel], seq[sel])
            m[f"pb.same_motion_distance.{name}"], m[f"pb.between_motion_distance.{name}"] = same, between
            m[f"pb.same_motion_ratio.{name}"] = same / between
    stats = pb_analysis.per_tool(pb_values, tool)
    for t, s in stats.items():
        m[f"pb.variance.{t}"] = s["variance"]
    trained = [t for t in stats if (role[tool == t] != "unseen").all()]
    for u in (t for t in stats if t not in trained):
        for t in trained:
            m[f"pb.centroid_distance.{u}.{t}"] = float(np.linalg.norm(stats[u]["centroid"] - stats[t]["centroid"]))
    return {k: v for k, v in m.items() if np.isfinite(v)}


def _figures(st: runner.Stage, cfg, model: MTRNN, ex, x: torch.Tensor, cs0: torch.Tensor, pbv: torch.Tensor,
             tool: np.ndarray, role: np.ndarray) -> None:
    pb = pbv.numpy()
    coords, _, explained = pb_analysis.pca(pb)
    stats = pb_analysis.per_tool(coords, tool)
    scatter_figure(st.output("figures", "pb_pca.png"), coords, tool, role, {t: s["centroid"] for t, s in stats.items()},
                   f"PB space (PCA {100 * explained.sum():.0f} % of variance), select={cfg.babble.select.value}")
    artifacts.write_text(st.output("tables", "pb_variance.md"), variance_table(pb, tool, role))
    recording.predictions(st.output("recordings", "tools.rrd"), model, ex, x, cs0, cfg.mtrnn.record_sequences,
                          st.run.run_id, pbv, "tools")


def scatter_figure(path: Path, coords: np.ndarray, tools: np.ndarray, role: np.ndarray,
                   centroids: dict, title: str) -> Path:
    plt = figures.pyplot()
    fig, ax = plt.subplots(figsize=(5.5, 4.5))
    markers = {"train": "o", "heldout": "^", "unseen": "x"}
    palette = plt.get_cmap("tab10")
    for i, t in enumerate(dict.fromkeys(tools)):
        for r in ROLES:
            sel = (tools == t) & (role == r)
            if sel.any():
                ax.scatter(coords[sel, 0], coords[sel, 1], s=12, marker=markers[r], alpha=0.6, color=palette(i % 10),
                           label=f"{t} ({'trained' if r == 'train' else 'recognised, ' + r})")
        c = centroids[t]
        ax.scatter([c[0]], [c[1]], s=120, marker="*", color=palette(i % 10), edgecolors="black", zorder=5)
    ax.set_xlabel("PB PC 1")
    ax.set_ylabel("PB PC 2")
    ax.set_title(title)
    ax.legend(fontsize=7)
    fig.tight_layout()
    return figures.save_figure(path, fig)


def pb_table(arrays: dict) -> "pd.DataFrame":
    """Every sequence's PB with its tool, role and motion, and the PB space's two principal
    components: what a report draws Figs 13-16 from."""
    import pandas as pd

    coords, _, _ = pb_analysis.pca(arrays["pb"])
    table = pd.DataFrame({"tool": arrays["tool"], "role": arrays["role"], "motion": arrays["seq"]})
    for i in range(arrays["pb"].shape[1]):
        table[f"pb{i + 1}"] = arrays["pb"][:, i]
    for i in range(coords.shape[1]):
        table[f"pc{i + 1}"] = coords[:, i]
    return table


def variance_table(pb_values: np.ndarray, tool: np.ndarray, role: np.ndarray) -> str:
    stats = pb_analysis.per_tool(pb_values, tool)
    lines = ["| tool | how | sequences | PB variance | centroid |", "|---|---|---|---|---|"]
    for t, s in stats.items():
        how = "recognised" if (role[tool == t] == "unseen").all() else "trained"
        lines.append(f"| {t} | {how} | {s['n']} | {s['variance']:.4f} | "
                     f"{' '.join(f'{c:+.3f}' for c in s['centroid'])} |")
    return "\n".join(lines) + "\n"
