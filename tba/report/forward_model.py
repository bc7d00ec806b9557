"""Which training of the paper's model family learns what a motion does to the object? The
forward_model sweep's runs (sweeps/forward_model.yaml) as one table and one figure, one row
per job: a body recipe (its `mtrnn=` option and any mtrnn.* overrides) on one feature
extractor and seed.

Read from the MLflow runs alone: the primary run (stage evaluate, experiment forward_model)
for the forward model's fidelity on the goal episodes (the chain's link (b), beside "the object
stays where it started", per tool), the planners' success and the GP's own prediction; the
body run it used for the feature error against the mean sequence and the training minutes, and
its tools run for PB's silhouette and same-motion ratio (nested under it, or under the run that
computed a stage it found in the cache).

    python -m tba.report.forward_model [--scale paper] [--out reports/forward_model]
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np
import pandas as pd

from tba import figures
from tba.report import runs as rr

TITLE = "Which body recipe learns what a motion does"
INTRO = ("Each row is a body recipe (`mtrnn=` option and overrides, conf/mtrnn/) on one feature extractor, averaged "
         "over its seeds: the forward model's median final object error on the goal episodes, the goal's own motion "
         "given (`link_b_px`, the chain's link (b)), beside the object staying where it started (`stays_px`), the "
         "worst tool's ratio of the two, the GP's error on its own planned motions, the body's held-out feature error "
         "against the mean sequence's, success within 2 and 4 px over all goals, PB's silhouette by tool on the "
         "trained tools' sequences and the body's training minutes; the csv adds the paired p of the planner against "
         "the nearest motion.")
EXPERIMENT = "forward_model"
# what a row ran: a rerun of a recipe on its features replaces that pair's earlier rows
CONDITION = ("features", "recipe")
# the planners and the baselines a planner must beat, as the evaluate run names them
METHODS = {"plan": "eval.success", "nearest": "eval.nearest.success", "none": "eval.none.success",
           "outcome_gp": "eval.outcome_gp.success"}
RADII = (2, 4)


def recipe(run: pd.Series) -> str:
    """The body recipe of a job: its mtrnn choice, then the mtrnn.* and plan.* overrides it ran
    with (the planner searches the body: plan.space=motion is another recipe's row)."""
    choices = json.loads(run.get("tags.tba.choices") or "{}")
    extra = [o for o in str(run.get("tags.tba.overrides") or "").split() if o.startswith(("mtrnn.", "plan."))]
    return " ".join([choices.get("mtrnn", "default"), *extra])


def tool_ratios(run: pd.Series) -> dict[str, float]:
    """Per evaluated tool, link (b)'s median over its goals against "it stays"'s."""
    out = {}
    for col in run.index:
        if col.startswith("metrics.eval.chain.fidelity_px.") and not col.endswith(".all"):
            tool = col.rsplit(".", 1)[-1]
            stays = run.get(f"metrics.eval.chain.fidelity_baseline_px.{tool}", np.nan)
            if np.isfinite(run[col]) and np.isfinite(stays) and stays > 0:
                out[tool] = float(run[col] / stays)
    return out


def table(df: pd.DataFrame, scale: str) -> pd.DataFrame:
    """One row per finished forward_model job of `scale`."""
    rows, found = [], rr.jobs(df, EXPERIMENT, scale)
    # a job whose tools were a cache hit logs no body run: the run that computed them holds it
    used = rr.stage_runs(df, pd.DataFrame([p for p, _ in found])) if found else {}
    for p, job in found:
        b, t = used[p.run_id].get("body"), used[p.run_id].get("tools")
        if b is None or t is None:
            continue
        m = lambda run, name: run.get(f"metrics.{name}", np.nan)  # noqa: E731
        ratios = tool_ratios(p)
        row = {"recipe": recipe(p), "features": p.features, "seed": int(p.seed), "run_id": p.run_id,
               "commit": rr.commit_label(p),
               "link_b_px": m(p, "eval.chain.fidelity_px.all"), "stays_px": m(p, "eval.chain.fidelity_baseline_px.all"),
               "worst_tool_ratio": max(ratios.values(), default=np.nan),
               "worst_tool": max(ratios, key=ratios.get, default=""),
               "gp_predicted_px": m(p, "eval.chain.consistency_px.outcome_gp.all"),
               "feature_mse_ratio": m(b, "body.fidelity.feature_mse")
               / m(b, "body.fidelity.baseline.mean_sequence_mse"),
               "goal_feature_mse_ratio": m(p, "eval.chain.fidelity_feature_mse.all")
               / m(p, "eval.chain.fidelity_feature_baseline_mse.all"),
               "silhouette_trained": m(t, "pb.silhouette.trained"), "silhouette_heldout": m(t, "pb.silhouette.heldout"),
               "same_motion_ratio": m(t, "pb.same_motion_ratio.trained"),
               "body_train_min": m(b, "body.train_seconds") / 60}
        for method, prefix in METHODS.items():
            for r in RADII:
                row[f"{method} r{r}"] = m(p, f"{prefix}.all.r{r}")
        for r in RADII:
            row[f"plan - nearest p r{r}"] = m(p, f"eval.compare.nearest.all.r{r}.p")
        row["tools_min"] = rr.computed_seconds(df, job, "tools")[0] / 60
        rows.append(row)
    if not rows:
        return pd.DataFrame()
    return order(pd.DataFrame(rows))


def order(t: pd.DataFrame) -> pd.DataFrame:
    """Rows by features, then this project's training and the paper's first, then recipe and seed."""
    first = t.recipe.map({"default": 0, "paper": 1}).fillna(2)
    return t.assign(_first=first).sort_values(["features", "_first", "recipe", "seed"]).drop(columns="_first") \
        .reset_index(drop=True)


def summary(t: pd.DataFrame) -> pd.DataFrame:
    """Means over seeds per (features, recipe), as the report prints them (success in %)."""
    g = t.groupby(["features", "recipe"], sort=False)
    out = g[["link_b_px", "stays_px", "worst_tool_ratio", "gp_predicted_px", "feature_mse_ratio"]].mean().round(2)
    for method in ("plan", "nearest", "outcome_gp"):
        for r in RADII:
            out[f"{method} r{r} (%)"] = (100 * g[f"{method} r{r}"].mean()).round(0)
    out["silhouette (trained)"] = g.silhouette_trained.mean().round(3)
    out["body (min)"] = g.body_train_min.mean().round(1)
    out.insert(0, "seeds", g.seed.apply(lambda s: ",".join(str(v) for v in sorted(s))))
    return out.reset_index()


def figure(path: Path, t: pd.DataFrame) -> Path:
    """Two panels, one row of marks per recipe (and features), the mean over its seeds: link
    (b)'s median px beside "it stays" (open marks) and the GP's own prediction; the paper's
    planner, the nearest training motion and the GP's planner at 2 and 4 px."""
    from tba.figures import seaborn_theme

    sns = seaborn_theme()
    plt = figures.pyplot()
    g = t.groupby(["features", "recipe"], sort=False)
    s = g.mean(numeric_only=True).reset_index()
    seeds = g.seed.apply(lambda v: ",".join(str(x) for x in sorted(v))).reset_index(drop=True)
    # overrides on lines of their own; the seeds a row averages, since "it stays" differs by seed
    s["label"] = s.recipe.str.replace(" mtrnn.", "\n+ ", regex=False) + " (" + s.features + ", " \
        + seeds.map(lambda v: ("seeds " if "," in v else "seed ") + v) + ")"
    y = np.arange(len(s))
    fig, axes = plt.subplots(1, 2, figsize=(11, 2.2 + 0.4 * len(s)), sharey=True, layout="constrained")
    colors = sns.color_palette()
    a = axes[0]
    a.scatter(s.link_b_px, y, color=colors[0], label="the recipe's body, the goal's own motion (link b)", zorder=3)
    a.scatter(s.stays_px, y, facecolor="none", edgecolor="k", label='"the object stays where it started"', zorder=3)
    a.scatter(s.gp_predicted_px, y, marker="x", color=colors[3], label="GP, its own planned motion", zorder=3)
    a.set(xlabel="median final object error on the goals (px)", title="forward model: where does the object end?")
    a.set_xlim(left=0)
    a = axes[1]
    for (method, name), color, dy in zip((("plan", "the recipe's planner (plan)"), ("nearest", "nearest training motion"),
                                          ("outcome_gp", "GP planner")), colors, (-0.15, 0.0, 0.15)):
        for r, marker, fill in ((2, "o", color), (4, "s", "none")):  # each method a little apart: ties stay visible
            a.scatter(100 * s[f"{method} r{r}"], y + dy, marker=marker, facecolor=fill, edgecolor=color,
                      label=f"{name}, R = {r} px", zorder=3)
    a.set(xlabel="success over all goals (%)", title="planning from a goal image", xlim=(0, 100))
    axes[0].set_yticks(y, s.label)
    axes[0].set_ylim(len(s) - 0.5, -0.5)  # the first recipe on top, half a row of margin
    handles = [h for a in axes for h in a.get_legend_handles_labels()[0]]
    fig.legend(handles=handles, loc="outside lower center", ncol=3, fontsize=7, frameon=False)
    return figures.save_figure(path, fig)


def main(argv: list[str] | None = None) -> None:
    """python -m tba.report.forward_model [--scale paper] [--out reports/forward_model]: the
    sweep's table, figure and a README from the MLflow store ($MLFLOW_TRACKING_URI, else
    sqlite:///mlflow.db)."""
    from tba.report import study

    study.main(argv, sys.modules[__name__])


if __name__ == "__main__":
    main()
