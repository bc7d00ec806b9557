"""The report's figures (seaborn), drawn from MLflow metrics and table artifacts only.

Error bars and bands are the tables' 95 % intervals over seeds, inside each quantity's range
(tba/report/intervals.py).
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pandas as pd

from tba import figures
from tba.evaluation import methods
from tba.figures import seaborn_theme
from tba.report.claims import METHODS, TOOLS
from tba.report.intervals import NONNEG, UNIT, errorbar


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
        sns.barplot(data=data, x="what", y="value", errorbar=errorbar(NONNEG), ax=ax, hue="what", legend=False,
                    order=order, hue_order=order)
        ax.set_title(panel, fontsize=9)
        ax.set_xlabel("")
        ax.set_ylabel("")
    fig.tight_layout()
    return figures.save_figure(path, fig)


def pb_scatter(path: Path, tables: dict[str, pd.DataFrame], title: str) -> Path:
    """PB space (first two principal components), one panel per condition, a colour per tool,
    trained sequences as dots, held-out and recognised ones as crosses, centroids as stars
    (Fig. 16 names and zooms them); the legend beside the panels, off the data."""
    sns, plt = seaborn_theme(), figures.pyplot()
    fig, axes = plt.subplots(1, len(tables), figsize=(4.2 * len(tables) + 1.6, 4.0), squeeze=False)
    palette = dict(zip(TOOLS, sns.color_palette("tab10", len(TOOLS))))
    for j, (ax, (name, t)) in enumerate(zip(axes[0], tables.items())):
        kind = np.where(t.role == "train", "trained", np.where(t.role == "unseen", "recognised", "held out"))
        sns.scatterplot(data=t.assign(kind=kind), x="pc1", y="pc2", hue="tool", style="kind", palette=palette, s=14,
                        alpha=0.6, ax=ax, hue_order=[x for x in TOOLS if x in set(t.tool)], legend=j == len(tables) - 1)
        cen = t.groupby("tool")[["pc1", "pc2"]].mean()
        ax.scatter(cen.pc1, cen.pc2, marker="*", s=160, c=[palette.get(x, "k") for x in cen.index], edgecolors="k",
                   zorder=5)
        ax.set_title(name, fontsize=9)
        ax.set_xlabel("PB PC 1")
        ax.set_ylabel("PB PC 2")
    sns.move_legend(axes[0, -1], "upper left", bbox_to_anchor=(1.02, 1), fontsize=7, frameon=False)
    fig.suptitle(title + " (stars: each tool's centroid)", fontsize=10)
    fig.tight_layout()
    return figures.save_figure(path, fig)


def pb_centroids(path: Path, tables: dict[int, pd.DataFrame], shuffles: int = 200) -> Path:
    """Fig. 16: each tool's PB centroid (trained tools: their training sequences; the others:
    their recognised ones) in the first two principal components, a panel per seed, zoomed to
    the centroids. The grey disc is the shuffled-label null: 95 % of the centroids that tool
    groups of the same sizes, labels shuffled, land within it of the centre; a tool outside it
    sits apart from the rest more than chance puts it."""
    sns, plt = seaborn_theme(), figures.pyplot()
    fig, axes = plt.subplots(1, len(tables), figsize=(3.4 * len(tables) + 1.6, 4.0), squeeze=False)
    palette = dict(zip(TOOLS, sns.color_palette("tab10", len(TOOLS))))
    for ax, (seed, t) in zip(axes[0], sorted(tables.items())):
        t = t[(t.role == "train") | ~t.tool.isin(t.tool[t.role == "train"])]
        xy, tools = t[["pc1", "pc2"]].to_numpy(), t.tool.to_numpy()
        centre = xy.mean(0)
        cen = pd.DataFrame({g: xy[tools == g].mean(0) for g in dict.fromkeys(tools)}, index=["pc1", "pc2"]).T
        rng = np.random.default_rng(seed)
        null = [np.linalg.norm(xy[perm[tools == g]].mean(0) - centre)
                for perm in (rng.permutation(len(xy)) for _ in range(shuffles)) for g in cen.index]
        radius = float(np.quantile(null, 0.95))
        ax.add_patch(plt.Circle(centre, radius, color="0.85", zorder=0, label="shuffled labels, 95 %"))
        for g, row in cen.iterrows():  # colours name the tools (the legend): labels would collide
            ax.scatter(row.pc1, row.pc2, s=70, color=palette.get(g, "k"), edgecolors="k", zorder=3, label=g)
        span = max(np.abs(cen.to_numpy() - centre).max(), radius) * 1.3
        ax.set_xlim(centre[0] - span, centre[0] + span)
        ax.set_ylim(centre[1] - span, centre[1] + span)
        ax.set_aspect("equal")
        ax.set_title(f"seed {seed}", fontsize=9)
        ax.set_xlabel("PB PC 1")
        ax.set_ylabel("PB PC 2")
    axes[0, -1].legend(loc="upper left", bbox_to_anchor=(1.02, 1), fontsize=7, frameon=False)
    fig.suptitle("Fig. 16: PB centroid per tool (trained: bare, I, T; recognised: L, J, Y, C)\n"
                 "grey: 95 % of centroids with the tool labels shuffled", fontsize=9)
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
    sns.barplot(data=both, x="tool", y="relative", hue="source", errorbar=errorbar(NONNEG), ax=ax, order=list(TOOLS))
    ax.set_ylabel("PB variance / bare hand's")
    ax.set_xlabel("tool (bare: the bare hand; trained: bare, I, T; recognised: L, J, Y, C)")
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
                             "radius": float(m.group(4)), "success": float(value), "body": body(run)})
    keys = ["features", "seed", "method", "tool", "radius"]
    # sorted: MLflow's metric columns come in no fixed order, and the CSV should not churn
    return pd.DataFrame(rows, columns=[*keys, "success", "body"]).sort_values(keys, ignore_index=True)


def body(run: pd.Series) -> str:
    """What a run planned with: its body's cell and what the planner searched (plan.space)."""
    cell, space = run.get("params.mtrnn.cell"), run.get("params.plan.space")
    cell = "MTRNN" if pd.isna(cell) else str(cell).upper()  # runs before mtrnn.cell existed: the MTRNN
    return f"{cell} body, {'Cs(0) and PB' if pd.isna(space) or space == 'cs0' else space} searched"


# the paper's reported success (section 5.4): about 20-35 % within its small radius, over 50 % within its large one
PAPER_BANDS = {2.0: (0.20, 0.35), 4.0: (0.50, 1.0)}


def lines(names: set[str]) -> list[str]:
    """Fig. 17's lines among the methods `names`: the planners, then the baselines (the roles
    their modules declare, tba/evaluation/methods/), each in the report's order."""
    order = [*METHODS, *sorted(names - set(METHODS))]
    roles = {n: getattr(methods.described(n), "role", None) for n in names}
    return [n for role in (methods.Role.planner, methods.Role.baseline) for n in order if roles.get(n) == role]


def success_vs_radius(path: Path, curve: pd.DataFrame, title: str) -> Path:
    """Fig. 17: success within R over all goals, the planners against no motion, the nearest
    motion and the oracle, a panel per extractor; R = 2 and 4 px marked with the paper's
    reported ranges as bars; the planner's band: its 95 % interval over seeds. The other
    methods are in the tables."""
    sns, plt = seaborn_theme(), figures.pyplot()
    feats = sorted(curve.features.unique())
    shown = lines(set(curve.method))
    every = lines(set(METHODS) | set(shown))  # one colour per method in every report, whichever it ran
    palette = dict(zip(every, sns.color_palette("tab10" if len(every) <= 10 else "husl", len(every))))
    dashes = {m: (1, 0) if methods.described(m).role == methods.Role.planner else (3, 2) for m in shown}
    fig, axes = plt.subplots(1, len(feats), figsize=(4.4 * len(feats) + 1.8, 3.8), squeeze=False)
    for j, feat in enumerate(feats):
        ax = axes[0, j]
        c = curve[(curve.features == feat) & (curve.tool == "all") & curve.method.isin(shown)]
        for r, (lo, hi) in PAPER_BANDS.items():
            ax.axvline(r, color="0.6", lw=0.8, ls=":", zorder=0)
            ax.add_patch(plt.Rectangle((r - 0.25, lo), 0.5, hi - lo, color="0.8", zorder=0,
                                       label="paper's reported range" if r == 2.0 else None))
        sns.lineplot(data=c, x="radius", y="success", hue="method", style="method", dashes=dashes,
                     errorbar=None, hue_order=shown, style_order=shown, palette=palette, ax=ax,
                     marker="o", markersize=3, legend=j == len(feats) - 1)
        # one band, the paper's planner's: six overlapping bands over a few seeds hide every line
        if "plan" in shown:
            sns.lineplot(data=c[c.method == "plan"], x="radius", y="success", errorbar=errorbar(UNIT),
                         color=palette["plan"], ax=ax, legend=False)
        ax.set_title(f"{feat.upper()} features, {' / '.join(sorted(set(c.body)))}:\nall goals", fontsize=9)
        ax.set_xlabel("radius R (px)")
        ax.set_ylabel("success: final error <= R")
        ax.set_ylim(0, 1)
    handles, labels = axes[0, -1].get_legend_handles_labels()
    axes[0, -1].legend(handles, labels, loc="upper left", bbox_to_anchor=(1.02, 1), fontsize=7, frameon=False)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    return figures.save_figure(path, fig)


def success_per_tool(path: Path, curve: pd.DataFrame, title: str) -> Path:
    """Fig. 17's per-tool curves as small multiples: the planner's success against R, one panel
    per tool, a line per extractor, no motion's dashed beside it; bands: 95 % interval over seeds."""
    sns = seaborn_theme()
    tools = [t for t in TOOLS if t in set(curve.tool)]
    c = curve[curve.tool.isin(tools) & curve.method.isin(["plan", "none"])].copy()
    c["line"] = np.where(c.method == "plan", "planner, " + c.features.str.upper(), "no motion")
    c = c[(c.method == "plan") | (c.features == c.features.min())]  # no motion's outcome is the extractor's none
    dashes = {line: (3, 2) if line == "no motion" else (1, 0) for line in c.line.unique()}
    g = sns.relplot(data=c, x="radius", y="success", hue="line", style="line", dashes=dashes, col="tool",
                    col_order=tools, col_wrap=4, kind="line", errorbar=errorbar(UNIT), height=2.2, aspect=1.0,
                    facet_kws={"ylim": (0, 1)})
    for ax in g.axes.flat:
        for r in PAPER_BANDS:
            ax.axvline(r, color="0.6", lw=0.8, ls=":", zorder=0)
    g.set_axis_labels("radius R (px)", "success")
    g.set_titles("{col_name}")
    g.figure.suptitle(title, fontsize=10)
    g.figure.tight_layout()
    sns.move_legend(g, "center", bbox_to_anchor=(0.87, 0.27), title=None, frameon=False)  # the grid's empty cell
    return figures.save_figure(path, g.figure)


def methods_at(path: Path, nums: pd.DataFrame, experiment: str, radii: tuple[str, ...], title: str) -> Path:
    """Success of every method at the headline radii (bars: mean over seeds, 95 % interval)."""
    sns, plt = seaborn_theme(), figures.pyplot()
    f = nums[(nums.figure == experiment) & nums.quantity.str.match(r"^\w+\.success\.all\.r")].copy()
    f["method"] = f.quantity.str.split(".").str[0]
    f["radius"] = "R = " + f.quantity.str.split(".success.all.r").str[1] + " px"
    f = f[f.radius.isin([f"R = {r[1:]} px" for r in radii])]
    fig, ax = plt.subplots(figsize=(7, 3.2))
    sns.barplot(data=f, x="method", y="value", hue="radius", errorbar=errorbar(UNIT), ax=ax,
                order=[m for m in METHODS if m in set(f.method)])
    ax.set_ylabel("success")
    ax.set_xlabel("")
    ax.set_ylim(0, 1)
    ax.set_title(title, fontsize=9)
    fig.tight_layout()
    return figures.save_figure(path, fig)
