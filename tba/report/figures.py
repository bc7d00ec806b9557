"""The report's figures (seaborn), drawn from MLflow metrics and table artifacts only.

Error bars and bands are the same Student-t 95 % intervals over seeds as the tables'.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pandas as pd

from tba import figures
from tba.report.claims import METHODS, TOOLS, over_seeds


def _t_interval(values) -> tuple[float, float]:
    _, lo, hi = over_seeds(values)
    m = float(np.mean(values))
    return (lo, hi) if np.isfinite(lo) else (m, m)


def seaborn_theme():
    figures.pyplot()  # the non-interactive backend first
    import seaborn as sns

    sns.set_theme(style="whitegrid", context="paper")
    return sns


def features(path: Path, nums: pd.DataFrame) -> Path:
    """Fig. 12: held-out reconstruction error and the moved object's position error, DNN vs
    SOM, each beside its trivial baseline."""
    sns, plt = seaborn_theme(), figures.pyplot()
    f = nums[nums.figure == "fig10_12"].copy()
    names = {"recon_mse.heldout": ("reconstruction MSE (held out)", "extractor"),
             "mean_image_mse.heldout": ("reconstruction MSE (held out)", "mean image"),
             "recon_mse.unseen": ("reconstruction MSE (unseen tools)", "extractor"),
             "mean_image_mse.unseen": ("reconstruction MSE (unseen tools)", "mean image"),
             "moved_object_px": ("moved object's position error (px)", "extractor"),
             "moved_object_start_px": ("moved object's position error (px)", "its start position")}
    f = f[f.quantity.isin(names)]
    f["panel"] = f.quantity.map(lambda q: names[q][0])
    f["what"] = [features_name if names[q][1] == "extractor" else names[q][1]
                 for q, features_name in zip(f.quantity, f.features.str.upper())]
    f = f.drop_duplicates(["panel", "what", "seed"])  # the baselines are logged by both extractors' runs
    panels = list(dict.fromkeys(n for n, _ in names.values()))
    fig, axes = plt.subplots(1, len(panels), figsize=(3.2 * len(panels), 3.2))
    for ax, panel in zip(np.atleast_1d(axes), panels):
        data = f[f.panel == panel]
        order = [w for w in ("DNN", "SOM") if w in set(data.what)] + sorted(set(data.what) - {"DNN", "SOM"})
        sns.barplot(data=data, x="what", y="value", errorbar=_t_interval, ax=ax, hue="what", legend=False,
                    order=order, hue_order=order)
        ax.set_title(panel, fontsize=9)
        ax.set_xlabel("")
        ax.set_ylabel("")
    fig.tight_layout()
    return figures.save_figure(path, fig)


def pb_scatter(path: Path, tables: dict[str, pd.DataFrame], title: str) -> Path:
    """PB space (first two principal components), one panel per condition, a colour per tool,
    trained sequences as dots, held-out and recognised ones as crosses, centroids as stars."""
    sns, plt = seaborn_theme(), figures.pyplot()
    fig, axes = plt.subplots(1, len(tables), figsize=(4.6 * len(tables), 4.2), squeeze=False)
    palette = dict(zip(TOOLS, sns.color_palette("tab10", len(TOOLS))))
    for ax, (name, t) in zip(axes[0], tables.items()):
        t = t.assign(kind=np.where(t.role == "train", "trained", np.where(t.role == "unseen", "recognised", "held out")))
        sns.scatterplot(data=t, x="pc1", y="pc2", hue="tool", style="kind", palette=palette, s=14, alpha=0.6, ax=ax,
                        hue_order=[x for x in TOOLS if x in set(t.tool)])
        cen = t.groupby("tool")[["pc1", "pc2"]].mean()
        ax.scatter(cen.pc1, cen.pc2, marker="*", s=160, c=[palette.get(x, "k") for x in cen.index], edgecolors="k",
                   zorder=5)
        for tool, row in cen.iterrows():
            ax.annotate(tool, (row.pc1, row.pc2), fontsize=8, xytext=(4, 4), textcoords="offset points")
        ax.set_title(name, fontsize=9)
        ax.set_xlabel("PB PC 1")
        ax.set_ylabel("PB PC 2")
        ax.legend(fontsize=6, loc="best")
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    return figures.save_figure(path, fig)


def pb_variance(path: Path, nums: pd.DataFrame, paper: dict[str, float]) -> Path:
    """Fig. 15-16's variance table as bars: each tool's PB variance relative to the bare
    hand's, here (mean over seeds) and in the paper."""
    sns, plt = seaborn_theme(), figures.pyplot()
    f = nums[(nums.figure == "fig15_16") & nums.quantity.str.startswith("variance.")].copy()
    f["tool"] = f.quantity.str.split(".").str[1]
    bare = f[f.tool == "bare"].set_index("seed").value
    f["relative"] = f.value / f.seed.map(bare)
    f["source"] = "this project"
    p = pd.DataFrame({"tool": list(paper), "relative": [v / paper["bare"] for v in paper.values()],
                      "source": "paper", "seed": -1})
    both = pd.concat([f[["tool", "relative", "source", "seed"]], p])
    fig, ax = plt.subplots(figsize=(6, 3.2))
    sns.barplot(data=both, x="tool", y="relative", hue="source", errorbar=_t_interval, ax=ax, order=list(TOOLS))
    ax.set_ylabel("PB variance / bare hand's")
    ax.set_xlabel("")
    fig.tight_layout()
    return figures.save_figure(path, fig)


RADIUS = re.compile(r"^metrics\.(eval(?:\.(\w+))?)\.success\.(\w+)\.r([0-9.]+)$")


def curves(primary: pd.DataFrame, experiment: str) -> pd.DataFrame:
    """Success against radius per (features, seed, method, tool) from the evaluate runs'
    eval[.<method>].success.<tool>.r<R> metrics."""
    rows = []
    for _, run in primary[primary.experiment == experiment].iterrows():
        for col, value in run.items():
            m = RADIUS.match(str(col))
            if m and pd.notna(value):
                method = m.group(2) or "plan"
                rows.append({"features": run.features, "seed": int(run.seed), "method": method, "tool": m.group(3),
                             "radius": float(m.group(4)), "success": float(value)})
    keys = ["features", "seed", "method", "tool", "radius"]
    # sorted: MLflow's metric columns come in no fixed order, and the CSV should not churn
    return pd.DataFrame(rows, columns=[*keys, "success"]).sort_values(keys, ignore_index=True)


def success_vs_radius(path: Path, curve: pd.DataFrame, title: str) -> Path:
    """Fig. 17: over all goals, every method; the planner per tool below. Bands: 95 %
    interval over seeds."""
    sns, plt = seaborn_theme(), figures.pyplot()
    feats = sorted(curve.features.unique())
    fig, axes = plt.subplots(2, len(feats), figsize=(5 * len(feats), 7.5), squeeze=False)
    for j, feat in enumerate(feats):
        c = curve[curve.features == feat]
        sns.lineplot(data=c[c.tool == "all"], x="radius", y="success", hue="method", errorbar=_t_interval,
                     hue_order=[m for m in METHODS if m in set(c.method)], ax=axes[0, j], marker="o", markersize=3)
        axes[0, j].set_title(f"{feat.upper()} features: all goals", fontsize=9)
        sns.lineplot(data=c[(c.method == "plan") & (c.tool != "all")], x="radius", y="success", hue="tool",
                     errorbar=_t_interval, hue_order=[t for t in TOOLS if t in set(c.tool)], ax=axes[1, j],
                     marker="o", markersize=3)
        axes[1, j].set_title(f"{feat.upper()} features: planner per tool", fontsize=9)
        for ax in axes[:, j]:
            ax.set_xlabel("radius R (px)")
            ax.set_ylabel("success within R")
            ax.set_ylim(0, 1)
            ax.legend(fontsize=7)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    return figures.save_figure(path, fig)


def methods_at(path: Path, nums: pd.DataFrame, experiment: str, radii: tuple[str, ...], title: str) -> Path:
    """Success of every method at the headline radii (bars: mean over seeds, 95 % interval)."""
    sns, plt = seaborn_theme(), figures.pyplot()
    f = nums[(nums.figure == experiment) & nums.quantity.str.match(r"^\w+\.success\.all\.r")].copy()
    f["method"] = f.quantity.str.split(".").str[0]
    f["radius"] = "R = " + f.quantity.str.split(".success.all.r").str[1] + " px"
    f = f[f.radius.isin([f"R = {r[1:]} px" for r in radii])]
    fig, ax = plt.subplots(figsize=(7, 3.2))
    sns.barplot(data=f, x="method", y="value", hue="radius", errorbar=_t_interval, ax=ax,
                order=[m for m in METHODS if m in set(f.method)])
    ax.set_ylabel("success")
    ax.set_xlabel("")
    ax.set_ylim(0, 1)
    ax.set_title(title, fontsize=9)
    fig.tight_layout()
    return figures.save_figure(path, fig)
