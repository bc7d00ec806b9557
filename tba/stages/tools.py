"""Stage `tools`: PB values bend the frozen body model to each tool (DESIGN.md section 6).

Phase 2: with W and b frozen (bit-identical afterwards), learn the PB weights V and, per
sequence of mtrnn.pb_tools, its PB vector and Cs(0). Phase 3, recognition: with every
weight fixed, fit PB and Cs(0) to the sequences of mtrnn.recognize_tools (unseen tools).
Logs the PB space: PCA scatter coloured by tool, per-tool centroids, the per-tool variance
table, the silhouette score of PB by tool, and a Rerun recording of predictions.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Optional

import numpy as np
import torch

from tba import artifacts, cache, figures, tracking
from tba.artifacts import load_arrays
from tba.config import ConfigError
from tba.model import fit, pb as pb_analysis
from tba.stages import babble as babble_stage
from tba.stages import body as body_stage
from tba.stages import features as features_stage

STAGE = "tools"
VERSION = 1


@dataclass
class ToolsResult:
    pb: np.ndarray  # (N, pb) one PB vector per sequence
    tool: np.ndarray  # (N,) tool name of each sequence
    recognised: np.ndarray  # (N,) bool: fitted by recognition (weights fixed), not trained
    V: np.ndarray  # PB weights
    path: Path
    cache_key: str
    cache_hit: bool
    run_id: str
    metrics: dict


def validate(cfg) -> None:
    body_stage.validate(cfg)
    m = cfg.mtrnn
    if m.tools_cs0 not in ("body", "learn"):
        raise ConfigError(f"mtrnn.tools_cs0 must be 'body' or 'learn', got {m.tools_cs0!r}")
    if len(m.pb_tools) < 1:
        raise ConfigError("mtrnn.pb_tools is empty: name the tools whose sequences train the PB weights")
    for key, names in (("mtrnn.pb_tools", m.pb_tools), ("mtrnn.recognize_tools", m.recognize_tools)):
        for name in names:
            features_stage.tool_cfg(cfg, name, key)


def _data(cfg, names: list[str], ex, parent: str) -> dict:
    out = {}
    for name in names:
        c = features_stage.tool_cfg(cfg, name, "mtrnn.pb_tools")
        r = babble_stage.run(c, quiet=True, parent=parent)
        seqs = body_stage.selected(r.arrays, cfg.babble.select)
        out[name] = (body_stage.teacher(ex, r.arrays, seqs), r.cache_key, seqs)
    return out


def scatter_figure(path: Path, coords: np.ndarray, tools: np.ndarray, recognised: np.ndarray,
                   centroids: dict, title: str) -> Path:
    plt = figures.pyplot()
    fig, ax = plt.subplots(figsize=(5.5, 4.5))
    for t in dict.fromkeys(tools):
        sel = tools == t
        marker = "x" if recognised[sel].all() else "o"
        pts = ax.scatter(coords[sel, 0], coords[sel, 1], s=12, marker=marker, alpha=0.6,
                         label=f"{t}{' (recognised)' if marker == 'x' else ''}")
        c = centroids[t]
        ax.scatter([c[0]], [c[1]], s=120, marker="*", color=pts.get_facecolor()[0] if marker == "o" else None,
                   edgecolors="black", zorder=5)
    ax.set_xlabel("PB PC 1")
    ax.set_ylabel("PB PC 2")
    ax.set_title(title)
    ax.legend(fontsize=7)
    fig.tight_layout()
    return figures.save_figure(path, fig)


def run(cfg, quiet: bool = False, parent: Optional[str] = None) -> ToolsResult:
    validate(cfg)
    m = cfg.mtrnn
    with tracking.stage_run(cfg, STAGE, "pending", run_name="tools", parent=parent) as sr:
        body = body_stage.run(cfg, quiet=True, parent=sr.run_id)
        model, ex = body.model, body.features.extractor
        trained = list(m.pb_tools)
        unseen = [t for t in m.recognize_tools if t not in trained]
        data = _data(cfg, trained + unseen, ex, sr.run_id)
        key = cache.key(STAGE, VERSION, {"body": body.cache_key, "pb_epochs": m.pb_epochs, "pb_lr": m.pb_lr,
                                         "tools_cs0": m.tools_cs0,
                                         "recognition_epochs": m.recognition_epochs, "feedback": m.feedback,
                                         "data": {t: data[t][1] for t in trained + unseen}, "trained": trained})
        sr.client.set_tag(sr.run_id, "tba.cache_key", key)
        entry = cache.entry(cfg.paths.cache, STAGE, key)
        path = entry / "tools.npz"
        train_x = torch.cat([data[t][0] for t in trained])
        train_tool = np.concatenate([[t] * len(data[t][0]) for t in trained])
        before = {k: v.detach().clone() for k, v in (("W", model.W), ("b", model.b))}
        hit = path.exists()
        if hit:
            arrays, _ = load_arrays(path, what="tools result")
            with torch.no_grad():
                model.V.copy_(torch.from_numpy(arrays["V"]))
            pb_all, cs0_all = arrays["pb"], arrays["cs0"]
        else:
            artifacts.remove_stale_temporaries(entry)
            reuse = m.tools_cs0 == "body"
            body_cs0 = lambda t: torch.from_numpy(body.cs0_by_sequence[data[t][2]])  # noqa: E731
            cs0 = torch.cat([body_cs0(t) for t in trained]) if reuse else torch.zeros(len(train_x), model.sizes.slow)
            pbv = torch.zeros(len(train_x), model.sizes.pb)
            torch.manual_seed(m.seed)
            with torch.no_grad():  # small random PB weights: zero V would give PB no gradient
                model.V.normal_(0.0, 0.1, generator=torch.Generator().manual_seed(m.seed))

            def report(row):
                tracking.log_metrics(sr, {"pb.curve.loss": row["loss"]}, step=row["step"])
                if row["step"] % 500 == 0:
                    print(f"  tools: PB epoch {row['step']}, {row['seconds']:.1f} s, loss {row['loss']:.5f}", flush=True)

            fit.fit(model, train_x, cs0, pbv, [model.V, pbv] + ([] if reuse else [cs0]), m.feedback, m.pb_epochs,
                    m.pb_lr, report)
            parts_pb, parts_cs0 = [pbv.detach().numpy()], [cs0.detach().numpy()]
            for t in unseen:
                c, p, _ = body_stage.recognise(model, data[t][0], cfg, with_pb=True, cs0=body_cs0(t) if reuse else None)
                parts_pb.append(p.numpy())
                parts_cs0.append(c.numpy())
            pb_all, cs0_all = np.concatenate(parts_pb), np.concatenate(parts_cs0)
            artifacts.save_arrays(path, {"V": model.V.detach().numpy(), "pb": pb_all, "cs0": cs0_all},
                                  {"format": "tba.tools", "version": VERSION, "trained": trained, "unseen": unseen})
        for k, v in before.items():
            if not torch.equal(v, getattr(model, k)):
                raise RuntimeError(f"the tools phase changed body weight {k}: it must stay frozen")
        tool = np.concatenate([train_tool, *[[t] * len(data[t][0]) for t in unseen]])
        recognised = np.isin(tool, unseen)
        all_x = torch.cat([data[t][0] for t in trained + unseen])
        metrics = analyse(pb_all, tool, recognised)
        metrics["pb.train_mse"] = fit.mse(model, train_x, torch.from_numpy(cs0_all[: len(train_x)]),
                                          torch.from_numpy(pb_all[: len(train_x)]), 0.0)
        if unseen:
            n = len(train_x)
            metrics["pb.recognition_mse"] = fit.mse(model, all_x[n:], torch.from_numpy(cs0_all[n:]),
                                                    torch.from_numpy(pb_all[n:]), 0.0)
        sr.client.set_tag(sr.run_id, "tba.cache_hit", str(hit).lower())
        tracking.log_metrics(sr, {k: v for k, v in metrics.items() if isinstance(v, float)})
        coords, _, explained = pb_analysis.pca(pb_all)
        stats = pb_analysis.per_tool(coords, tool)
        fig = scatter_figure(sr.files / "pb_pca.png", coords, tool, recognised,
                             {t: s["centroid"] for t, s in stats.items()},
                             f"PB space (PCA {100 * explained.sum():.0f} % of variance), select={cfg.babble.select}")
        tracking.log_artifact(sr, fig, "figures")
        table = variance_table(pb_all, tool, recognised)
        tab = artifacts.write_text(sr.files / "pb_variance.md", table)
        tracking.log_artifact(sr, tab, "tables")
        rrd = body_stage.record(sr.files / "tools.rrd", model, ex, all_x, torch.from_numpy(cs0_all),
                                cfg.mtrnn.record_sequences, sr.run_id, torch.from_numpy(pb_all), "tools")
        tracking.log_artifact(sr, rrd, "recordings")
    if not quiet:
        print(f"tools: PB of {len(train_x)} sequences of {', '.join(trained)} trained, {', '.join(unseen) or 'none'} "
              f"recognised{' (cache hit)' if hit else ''}; PB silhouette by tool {metrics['pb.silhouette']:.3f}")
        print(table)
        print(f"  PB values  {path}")
        print(f"  MLflow     {tracking.describe(sr)}")
        print(f"  figure     {fig}")
    return ToolsResult(pb_all, tool, recognised, model.V.detach().numpy(), path, key, hit, sr.run_id, metrics)


def analyse(pb_values: np.ndarray, tool: np.ndarray, recognised: np.ndarray) -> dict:
    m = {"pb.silhouette": pb_analysis.silhouette(pb_values, tool)}
    trained = ~recognised
    if len(set(tool[trained])) > 1:
        m["pb.silhouette.trained"] = pb_analysis.silhouette(pb_values[trained], tool[trained])
    for t, s in pb_analysis.per_tool(pb_values, tool).items():
        m[f"pb.variance.{t}"] = s["variance"]
    return m


def variance_table(pb_values: np.ndarray, tool: np.ndarray, recognised: np.ndarray) -> str:
    stats = pb_analysis.per_tool(pb_values, tool)
    lines = ["| tool | how | sequences | PB variance | centroid |", "|---|---|---|---|---|"]
    for t, s in stats.items():
        how = "recognised" if recognised[tool == t].all() else "trained"
        lines.append(f"| {t} | {how} | {s['n']} | {s['variance']:.4f} | "
                     f"{' '.join(f'{c:+.3f}' for c in s['centroid'])} |")
    return "\n".join(lines) + "\n"
