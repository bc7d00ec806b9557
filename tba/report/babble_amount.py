"""How much babbling does the body need? The babble_amount sweep's runs as one table and one
figure: the forward model's fidelity, planner success and each stage's time against the number
of bare-hand sequences the body learnt from (sweeps/babble_amount.yaml).

Read from the MLflow runs alone: each job's primary run (stage evaluate, experiment
babble_amount) for the success rates, its nested body run for the fidelity and the sequence
count, every nested run for the time its stage computed (cache misses only).
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pandas as pd

from tba import figures
from tba.report import runs as rr

TITLE = "How much babbling the body needs"
INTRO = ("The body learnt from each amount of bare-hand babbling, everything else fixed: the forward model's median "
         "final object error (joints given, features closed loop) on the body's held-out motions and on the goal "
         "episodes (where the object moved), each beside the object staying where it started, the paper's planner and "
         "the nearest training motion at 2 and 4 px, and the minutes the body and evaluate stages computed (wall; CPU "
         "seconds per stage in the csv).")
EXPERIMENT = "babble_amount"
# (metric of the primary run, column): the planners beside the baselines at the two radii
SUCCESS = [(f"eval.{m}success.all.r{r}", f"{name} r{r}") for m, name in
           (("paper.", "paper planner"), ("", "motion planner"), ("nearest.", "nearest"), ("shoot.", "shoot"))
           for r in (2, 4)]


# the evaluate run's chain (tba/evaluation/chain.py) on the goal episodes, where the object moved
CHAIN = [("eval.chain.fidelity_px.all", "goal_fidelity_px"), ("eval.chain.fidelity_baseline_px.all", "goal_stays_px"),
         ("eval.chain.features_px.all", "goal_features_px"), ("eval.chain.consistency_px.all", "consistency_px")]


def table(df: pd.DataFrame, scale: str) -> pd.DataFrame:
    """One row per finished babble_amount job of `scale`: sequences, fidelity (px), success,
    each stage's wall and CPU seconds, and the commit it ran (a sweep run across commits shows it)."""
    rows, jobs = [], rr.jobs(df, EXPERIMENT, scale)
    stages = rr.stages_of(pd.concat([job for _, job in jobs])) if jobs else []  # each one timed
    for p, job in jobs:
        body = job[job["tags.tba.stage"] == "body"]
        if body.empty:
            continue
        b = body.iloc[0]
        row = {"seed": p.seed, "run_id": p.run_id, "commit": rr.commit_label(p),
               "sequences": sum(b.get(f"metrics.body.sequences.{k}", 0.0) for k in ("train", "validation", "heldout")),
               "fidelity_px": b.get("metrics.body.fidelity.final_px", np.nan),
               "start_px": b.get("metrics.body.fidelity.baseline.start_px", np.nan),
               "feature_mse": b.get("metrics.body.fidelity.feature_mse", np.nan),
               "mean_sequence_mse": b.get("metrics.body.fidelity.baseline.mean_sequence_mse", np.nan)}
        row.update({col: p.get(f"metrics.{metric}", np.nan) for metric, col in SUCCESS + CHAIN})
        for stage in stages:
            row[f"{stage}_s"], row[f"{stage}_cpu_s"] = rr.computed_seconds(df, job, stage)
        rows.append(row)
    return pd.DataFrame(rows).sort_values(["sequences", "seed"]).reset_index(drop=True) if rows else pd.DataFrame()


def figure(path: Path, t: pd.DataFrame) -> Path:
    """Three panels against the sequences (log axis): fidelity (px) beside the object's start,
    success at 2 and 4 px per method, each stage's minutes; the report's seaborn style, each
    legend under its panel."""
    from tba.figures import seaborn_theme

    seaborn_theme()
    plt = figures.pyplot()
    g = t.groupby("sequences").mean(numeric_only=True).reset_index()
    fig, axes = plt.subplots(1, 3, figsize=(12.5, 5.4))
    a = axes[0]
    a.plot(g.sequences, g.fidelity_px, "o-", color="C0", label="held-out body motions: model")
    # most held-out babbling motions never move the object, so "it stays" is exact for them: 0 px
    a.plot(g.sequences, g.start_px, "o--", color="C0", alpha=0.5,
           label="... the object stays (0 px: most of them never move it)")
    a.plot(g.sequences, g.goal_fidelity_px, "s-", color="C1", label="goal episodes (moved): model")
    a.plot(g.sequences, g.goal_stays_px, "s--", color="C1", alpha=0.5, label="... the object stays")
    a.set_ylim(bottom=-0.3)
    a.set(ylabel="median final object error (px)", title="forward model, joints given")
    a = axes[1]
    for (name, style), color in zip((("paper planner", "-"), ("motion planner", "-"), ("nearest", "--"),
                                      ("shoot", ":")), ("C0", "C1", "C2", "C3")):
        for r, marker in ((2, "o"), (4, "s")):
            col = f"{name} r{r}"
            if g[col].notna().any():
                a.plot(g.sequences, 100 * g[col], linestyle=style, marker=marker, color=color,
                       label=f"{name}, R = {r} px")
    a.set(ylabel="success over all goals (%)", title="planning from a goal image", ylim=(0, 100))
    a = axes[2]
    for stage in (c.removesuffix("_cpu_s") for c in t.columns if c.endswith("_cpu_s")):  # table()'s stages
        if g[f"{stage}_s"].notna().any() and (g[f"{stage}_s"] > 0).any():
            a.plot(g.sequences, g[f"{stage}_s"] / 60, "o-", label=stage)
    a.set(ylabel="minutes computing (cold cache)", title="cost per stage", yscale="log")
    for a in axes:
        a.set_xscale("log", base=2)
        a.set_xticks(g.sequences, [f"{int(n)}" for n in g.sequences])
        a.minorticks_off()
        a.set_xlabel("bare-hand babbling sequences of the body")
        a.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.2), frameon=False,
                 ncol=2 if a is axes[1] else 1)
    fig.tight_layout()
    return figures.save_figure(path, fig)


def summary(t: pd.DataFrame) -> pd.DataFrame:
    """Means over seeds per amount, as the report prints them (success in %, times in minutes)."""
    g = t.groupby("sequences")
    out = g.mean(numeric_only=True)[["fidelity_px", "start_px", "goal_fidelity_px", "goal_stays_px"]].round(1)
    for col in ("paper planner r2", "paper planner r4", "nearest r2", "nearest r4"):
        out[f"{col} (%)"] = (100 * g[col].mean()).round(0)
    for stage in ("body", "evaluate"):
        out[f"{stage} (min)"] = (g[f"{stage}_s"].mean() / 60).round(1)
    out.insert(0, "seeds", g.size())
    out = out.reset_index()
    out["sequences"] = out.sequences.astype(int)
    return out


def main(argv: list[str] | None = None) -> None:
    """python -m tba.report.babble_amount [--scale paper] [--out reports/babble_amount]: the
    sweep's table, figure and a README from the MLflow store ($MLFLOW_TRACKING_URI, else
    sqlite:///mlflow.db), without the paper's other experiments."""
    from tba.report import study

    study.main(argv, sys.modules[__name__])


if __name__ == "__main__":
    main()
