"""The evaluation's figures: success against radius (the paper's Fig. 17), filmstrips of
goal, planned prediction and execution (Figs 18-22), and generated against training joint
trajectories (Fig. 23)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from tba import figures
from tba.evaluation import known, scoring
from tba.features import extractor as fx


def success_vs_radius(path: Path, curves: pd.DataFrame, tools: list[str], title: str) -> Path:
    """curves: rows (method, tool, radius, rate, low, high). One panel per tool and one for all
    goals; the planner solid with its Wilson band, every baseline dashed."""
    plt = figures.pyplot()
    import seaborn as sns

    panels = tools + ["all"]
    cols = min(4, len(panels))
    rows = -(-len(panels) // cols)
    fig, axes = plt.subplots(rows, cols, figsize=(3.4 * cols, 2.8 * rows), squeeze=False, sharex=True, sharey=True)
    methods = list(dict.fromkeys(curves["method"]))
    palette = dict(zip(methods, sns.color_palette("tab10", len(methods))))
    for ax, tool in zip(axes.flat, panels):
        for m in methods:
            c = curves[(curves.method == m) & (curves.tool == tool)]
            if c.empty:
                continue
            style = "-" if m == "plan" else "--"
            ax.plot(c.radius, c.rate, style, color=palette[m], label=m, lw=2 if m == "plan" else 1)
            if m == "plan":
                ax.fill_between(c.radius, c.low, c.high, color=palette[m], alpha=0.2)
        ax.set_title(tool)
        ax.set_ylim(0, 1)
        ax.grid(alpha=0.3)
    for ax in axes.flat[len(panels):]:
        ax.axis("off")
    for ax in axes[-1]:
        ax.set_xlabel("radius R (px)")
    for ax in axes[:, 0]:
        ax.set_ylabel("success (error <= R)")
    axes.flat[0].legend(fontsize=7)
    fig.suptitle(title)
    fig.tight_layout()
    return figures.save_figure(path, fig)


def filmstrip(path: Path, goal: np.ndarray, predicted: np.ndarray, executed: np.ndarray, period_s: float,
              title: str, frames: int = 6) -> Path:
    """Per example goal, two rows: [goal image | planned prediction at `frames` steps] and
    [start frame | executed frames at the same steps]. goal (G, H, W) uint8, predicted
    (G, T - 1, H, W) in [0, 1] (prediction t is of frame t + 1), executed (G, T, H, W) uint8."""
    G, T = executed.shape[:2]
    steps = np.unique(np.linspace(1, T - 1, frames).round().astype(int))
    tiles, rows = [], []
    for g in range(G):
        tiles.append([goal[g]] + [figures.to_uint8(predicted[g, s - 1]) for s in steps])
        tiles.append([executed[g, 0]] + [executed[g, s] for s in steps])
        rows += [f"goal {g}: goal | predicted", f"goal {g}: start | executed"]
    cols = ["goal / start"] + [f"t = {s * period_s:.1f} s" for s in steps]
    return figures.labelled_grid(path, np.array(tiles), rows, cols, title)


def recovered(table: pd.DataFrame, arrays: dict, radius: float, n: int) -> list[int]:
    """Up to n goal rows of `arrays` (gen.arrays) that the first plan missed by more than
    `radius` px and re-planning reached within it, the largest improvement first."""
    a, b = (table[table.method == m].set_index(["tool", "goal"]).error_px for m in ("plan", "replan"))
    both = pd.DataFrame({"plan": a, "replan": b}).dropna()
    fixed = both[(both.plan > radius) & (both.replan <= radius)]
    fixed = fixed.assign(gain=fixed.plan - fixed.replan).sort_values("gain", ascending=False)
    order = {(t, int(g)): i for i, (t, g) in enumerate(zip(arrays["tool"], arrays["goal"]))}
    return [order[t, int(g)] for t, g in fixed.index[:n]]


def recovery(path: Path, goal: np.ndarray, planned: np.ndarray, replanned: np.ndarray, labels: list[str],
             period_s: float, title: str, frames: int = 6) -> Path:
    """Per goal, two rows: [goal image | the first plan executed blind] and [goal image | the
    re-planned motion executed], at the same `frames` times. goal (G, H, W), planned and
    replanned (G, T, H, W) uint8; labels name each goal (tool, goal, both errors)."""
    T = planned.shape[1]
    steps = np.unique(np.linspace(0, T - 1, frames).round().astype(int))
    tiles, rows = [], []
    for g in range(len(goal)):
        tiles += [[goal[g]] + [planned[g, s] for s in steps], [goal[g]] + [replanned[g, s] for s in steps]]
        rows += [f"{labels[g]}: plan", f"{labels[g]}: replan"]
    cols = ["goal"] + [f"t = {s * period_s:.1f} s" for s in steps]
    return figures.labelled_grid(path, np.array(tiles), rows, cols, title)


def trajectories(path: Path, examples: list[dict], distances: np.ndarray, joint_names: list[str],
                 period: float) -> Path:
    """Left: example generated joint trajectories (solid) against the nearest training
    trajectory (dashed); right: that distance (RMS over samples and joints, rad) over all goals."""
    plt = figures.pyplot()
    J = len(joint_names)
    fig, axes = plt.subplots(1, J + 1, figsize=(3.3 * (J + 1), 3.0))
    colors = plt.get_cmap("tab10")
    for i, ex in enumerate(examples):
        t = np.arange(len(ex["planned"])) * period
        for j in range(J):
            axes[j].plot(t, ex["planned"][:, j], "-", color=colors(i % 10), label=ex["label"] if j == 0 else None)
            axes[j].plot(t, ex["nearest"][:, j], "--", color=colors(i % 10))
    for j, name in enumerate(joint_names):
        axes[j].set_title(name)
        axes[j].set_xlabel("time (s)")
    axes[0].set_ylabel("angle (rad): generated -, nearest training --")
    axes[0].legend(fontsize=6)
    axes[J].hist(distances, bins=30, color="gray")
    axes[J].set_xlabel("RMS distance to the nearest training trajectory (rad)")
    axes[J].set_ylabel("goals")
    fig.tight_layout()
    return figures.save_figure(path, fig)


def draw(output, cfg, gen, curves: pd.DataFrame, outcomes: dict) -> float:
    """Figs 17-23 of one evaluation, under output(folder, name); returns the median RMS distance
    (rad) of the planned joint trajectories to the nearest training ones."""
    a, ex = gen.arrays, gen.tools.body.features.extractor
    F = ex.n_features
    untrained = scoring.goal_set(cfg) != "trained"
    success_vs_radius(output("figures", "fig17_success_vs_radius.png"), curves, list(cfg.eval.tools),
                      f"success vs radius ({scoring.goal_set(cfg)}; planner solid with Wilson 95 % band)")
    for t in cfg.eval.tools:
        rows = [r for r in np.flatnonzero(a["tool"] == t) if r in outcomes["kept"]]
        if not rows:
            continue
        name = f"fig22_untrained_start_{t}.png" if untrained else f"fig18_21_filmstrip_{t}.png"
        filmstrip(output("figures", name), a["goal_image"][rows], fx.decode(ex, a["plan.prediction"][rows][..., :F]),
                  np.stack([outcomes["kept"][r]["images"] for r in rows]), cfg.babble.sample_period_s,
                  f"tool {t}: the planner's predicted frames against the executed ones")
    dist = np.sqrt(((a["plan.samples"] - trained_nearest(a["plan.samples"], gen)) ** 2).mean((1, 2)))
    examples = [{"label": f"{a['tool'][r]} goal {a['goal'][r]}", "planned": a["plan.samples"][r],
                 "nearest": trained_nearest(a["plan.samples"][r:r + 1], gen)[0]}
                for r in sorted(outcomes["kept"])[: 2 * cfg.eval.example_goals]]
    trajectories(output("figures", "fig23_trajectories.png"), examples, dist,
                 [j.name for j in cfg.scene.arm.joints if j.moving], cfg.babble.sample_period_s)
    return float(np.median(dist))


def trained_nearest(samples: np.ndarray, gen) -> np.ndarray:
    """(B, T, J): for each generated joint trajectory, the nearest training trajectory (RMS)."""
    train = known.training_rows(gen.tools)[1]  # (M, T, J)
    d = ((samples[:, None] - train[None]) ** 2).mean((2, 3))  # (B, M)
    return train[d.argmin(1)]
