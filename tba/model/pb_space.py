"""The PB space of a tools result (docs/method.md, "PB"): silhouette by tool, same-motion
distances, per-tool variance and centroids, and the tables and figure Figs 13-16 are drawn
from."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from tba import figures
from tba.model import pb as pb_analysis

ROLES = ("train", "heldout", "unseen")  # PB trained; recognised on a trained tool's held-out sequence; unseen tool


def scored_rows(role: np.ndarray, per_tool: bool) -> np.ndarray:
    """(N,) the rows the PB space is scored on: all, or with one PB per trained tool
    (mtrnn.pb_per=tool, which separates the training rows by construction) the recognised ones."""
    return role != "train" if per_tool else np.ones(len(role), bool)


def analyse(pb_values: np.ndarray, tool: np.ndarray, role: np.ndarray, seq: np.ndarray,
            per_tool: bool = False) -> dict:
    """Silhouette of PB by tool over all sequences and per role; the same-motion PB distance
    between tools against the distance between motions; per-tool variance; the unseen
    tools' centroids' distances to the trained tools'. With `per_tool` (mtrnn.pb_per=tool)
    the training rows share their tool's PB, which separates them by construction: they are
    left out of the silhouettes, distances and variances: only recognised rows are scored."""
    scored = scored_rows(role, per_tool)
    m = {"silhouette": pb_analysis.silhouette(pb_values[scored], tool[scored])}
    for r in ("heldout",) if per_tool else ("train", "heldout"):
        sel = role == r
        name = "trained" if r == "train" else r
        if len(set(tool[sel])) > 1:
            m[f"silhouette.{name}"] = pb_analysis.silhouette(pb_values[sel], tool[sel])
            same, between = pb_analysis.motion_distances(pb_values[sel], tool[sel], seq[sel])
            m[f"same_motion_distance.{name}"], m[f"between_motion_distance.{name}"] = same, between
            m[f"same_motion_ratio.{name}"] = same / between
    stats = pb_analysis.per_tool(pb_values[scored], tool[scored])
    for t, s in stats.items():
        m[f"variance.{t}"] = s["variance"]
    trained = [t for t in stats if (role[tool == t] != "unseen").all()]
    # a trained tool's centre: its centroid, or with per_tool the one PB its training rows share
    centre = {t: pb_values[(tool == t) & (role == "train")].mean(0) if per_tool else stats[t]["centroid"]
              for t in trained}
    for u in (t for t in stats if t not in trained):
        for t in trained:
            m[f"centroid_distance.{u}.{t}"] = float(np.linalg.norm(stats[u]["centroid"] - centre[t]))
    return {k: v for k, v in m.items() if np.isfinite(v)}


def start_rows(tool: np.ndarray, role: np.ndarray, name: str) -> np.ndarray:
    """(N,) the rows whose PB a plan for tool `name` starts from (their centroid): a trained
    tool's training rows, an unseen tool's recognised ones."""
    rows = tool == name
    trained = rows & (role == "train")
    return trained if trained.any() else rows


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


def pb_table(arrays: dict):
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


def variance_table(pb_values: np.ndarray, tool: np.ndarray, role: np.ndarray, per_tool: bool = False) -> str:
    """Each tool's PB count, variance and centroid, over the rows `analyse` scores."""
    scored = scored_rows(role, per_tool)
    stats = pb_analysis.per_tool(pb_values[scored], tool[scored])
    lines = ["| tool | how | sequences | PB variance | centroid |", "|---|---|---|---|---|"]
    for t, s in stats.items():
        how = "recognised" if (role[tool == t] == "unseen").all() else "trained"
        lines.append(f"| {t} | {how} | {s['n']} | {s['variance']:.4f} | "
                     f"{' '.join(f'{c:+.3f}' for c in s['centroid'])} |")
    return "\n".join(lines) + "\n"
