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

NOT_A_COPY_RAD = 0.05  # RMS joint distance (rad, ~3 deg) above which a generated trajectory is a new one


def success_vs_radius(path: Path, curves: pd.DataFrame, tools: list[str], title: str) -> Path:
    """curves: rows (method, tool, radius, rate, low, high). One panel per tool and one for all
    goals; the planner solid with its Wilson band, every baseline dashed."""
    sns, plt = figures.seaborn_theme(), figures.pyplot()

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
              title: str, labels: list[str], frames: int = 6) -> Path:
    """Per example goal, two rows: [goal image | planned prediction at `frames` steps] and
    [start frame | executed frames at the same steps]. goal (G, H, W) uint8, predicted
    (G, T - 1, H, W) in [0, 1] (prediction t is of frame t + 1), executed (G, T, H, W) uint8;
    labels name each goal (which goal, its final error, success)."""
    G, T = executed.shape[:2]
    steps = np.unique(np.linspace(1, T - 1, frames).round().astype(int))
    tiles, rows = [], []
    for g in range(G):
        tiles.append([goal[g]] + [figures.to_uint8(predicted[g, s - 1]) for s in steps])
        tiles.append([executed[g, 0]] + [executed[g, s] for s in steps])
        rows += [f"{labels[g]}: goal | predicted", "start | executed"]
    cols = ["goal / start"] + [f"t = {s * period_s:.1f} s" for s in steps]
    return figures.labelled_grid(path, np.array(tiles), rows, cols, title)


def planner_errors(table: pd.DataFrame, arrays: dict) -> np.ndarray:
    """(G,) the planner's final error (px) of each goal row of `arrays` (gen.arrays); NaN where
    it made no attempt."""
    err = table[table.method == "plan"].set_index(["tool", "goal"]).error_px
    return np.array([err.get((t, int(g)), np.nan) for t, g in zip(arrays["tool"], arrays["goal"])], float)


def examples(errors: np.ndarray, tools: np.ndarray, radius: float, n: int) -> list[int]:
    """Up to n goal rows per tool for the filmstrips, successes (error <= radius) and failures
    both: the first ceil(n / 2) successes in goal order, then the first failures (more of
    either where the other runs short). Goal order, not error order: no picking of the best."""
    out = []
    for t in dict.fromkeys(tools):
        rows = np.flatnonzero((tools == t) & np.isfinite(errors))
        hit, miss = [r for r in rows if errors[r] <= radius], [r for r in rows if errors[r] > radius]
        k = min(len(hit), max(-(-n // 2), n - len(miss)))
        out += sorted(hit[:k] + miss[:n - k])
    return out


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


def trajectories(path: Path, examples: list[dict], generated: np.ndarray, own: np.ndarray, threshold: float,
                 joint_names: list[str], period: float) -> Path:
    """Left: example generated joint trajectories (solid) against their nearest training
    trajectory (dashed); right: that distance (RMS over samples and joints, rad) for the
    successful plans, beside the goal episodes' own motions' (fresh babbling of another seed:
    how new a motion the training never saw is), the "new motion" threshold marked."""
    figures.seaborn_theme()
    plt = figures.pyplot()
    J = len(joint_names)
    fig, axes = plt.subplots(1, J + 1, figsize=(3.4 * (J + 1), 3.4))
    colors = plt.get_cmap("tab10")
    for i, ex in enumerate(examples):
        t = np.arange(len(ex["planned"])) * period
        for j in range(J):
            axes[j].plot(t, ex["planned"][:, j], "-", color=colors(i % 10), label=ex["label"] if j == 0 else None)
            axes[j].plot(t, ex["nearest"][:, j], "--", color=colors(i % 10))
    for j, name in enumerate(joint_names):
        axes[j].set_title(f"{name} (solid: generated, dashed: nearest training)", fontsize=7)
        axes[j].set_xlabel("time (s)")
        axes[j].set_ylabel("joint angle (rad)")
    if examples:  # under the panels: inside one it covers the trajectories
        handles, labels = axes[0].get_legend_handles_labels()
        fig.legend(handles, labels, loc="lower center", bbox_to_anchor=(J / (2 * (J + 1)), 0), ncol=len(labels),
                   fontsize=7, frameon=False)
    bins = np.linspace(0, max(float(np.max(generated, initial=0)), float(np.max(own, initial=0)), threshold) * 1.05, 30)
    axes[J].hist(own, bins=bins, color="0.7", label=f"goals' own motions ({len(own)})")
    axes[J].hist(generated, bins=bins, histtype="step", lw=2, color="C0", label=f"successful plans ({len(generated)})")
    axes[J].axvline(threshold, color="k", ls=":", label=f"new above {threshold:g} rad")
    axes[J].set_xlabel("RMS distance to the nearest\ntraining trajectory (rad)")
    axes[J].set_ylabel("goals")
    axes[J].legend(fontsize=6)
    fig.tight_layout(rect=(0, 0.07 if examples else 0, 1, 1))
    return figures.save_figure(path, fig)


def draw(output, cfg, gen, curves: pd.DataFrame, outcomes: dict, errors: np.ndarray, films: dict) -> dict[str, float]:
    """Figs 17-23 of one evaluation, under output(folder, name); errors (G,) are the planner's
    final errors, films {row: (T, H, W)} the executed frames of the filmstrips' goals. Returns
    the median RMS distance (rad) of the planned joint trajectories to the nearest training
    ones, over all plans and over the successful ones, and the goals' own motions'."""
    a, ex = gen.arrays, gen.tools.body.features.extractor
    F, r = ex.n_features, cfg.eval.headline_radii[-1]
    untrained = scoring.goal_set(cfg) != "trained"
    success_vs_radius(output("figures", "fig17_success_vs_radius.png"), curves, list(cfg.eval.tools),
                      f"success vs radius ({scoring.goal_set(cfg)}; planner solid with Wilson 95 % band)")
    nearest = trained_nearest(a["plan.samples"], gen)  # (G, T, J)
    dist = np.sqrt(((a["plan.samples"] - nearest) ** 2).mean((1, 2)))
    own = np.sqrt(((a["goal_joints"] - trained_nearest(a["goal_joints"], gen)) ** 2).mean((1, 2)))
    hit = errors <= r
    examples = [{"label": f"{a['tool'][i]} goal {a['goal'][i]}", "planned": a["plan.samples"][i], "nearest": nearest[i]}
                for i in np.flatnonzero(hit)[: 2 * cfg.eval.example_goals]]
    trajectories(output("figures", "fig23_trajectories.png"), examples, dist[hit], own, NOT_A_COPY_RAD,
                 [j.name for j in cfg.scene.arm.joints if j.moving], cfg.babble.sample_period_s)
    for t in cfg.eval.tools:
        rows = [i for i in films if a["tool"][i] == t]
        if not rows:
            continue
        name = f"fig22_untrained_start_{t}.png" if untrained else f"fig18_21_filmstrip_{t}.png"
        labels = [f"goal {a['goal'][i]}, {errors[i]:.1f} px {'hit' if errors[i] <= r else 'miss'}" for i in rows]
        filmstrip(output("figures", name), a["goal_image"][rows], fx.decode(ex, a["plan.prediction"][rows][..., :F]),
                  np.stack([films[i] for i in rows]), cfg.babble.sample_period_s,
                  f"tool {t}, seed {cfg.seed}: predicted against executed frames (hit: within {r:g} px of the goal)",
                  labels)
    return {"eval.trajectory_distance_rad.median": float(np.median(dist)),
            "eval.trajectory_distance_rad.success.median": float(np.median(dist[hit])) if hit.any() else float("nan"),
            "eval.trajectory_distance_rad.goal_motion.median": float(np.median(own))}


def trained_nearest(samples: np.ndarray, gen) -> np.ndarray:
    """(B, T, J): for each generated joint trajectory, the nearest training trajectory (RMS)."""
    train = known.training_rows(gen.tools)[1]  # (M, T, J)
    d = ((samples[:, None] - train[None]) ** 2).mean((2, 3))  # (B, M)
    return train[d.argmin(1)]
