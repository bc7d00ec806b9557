"""Paired comparisons on the goals themselves, from a run's per-goal table (tables/goals.csv):
the claims that compare two extractors, or two groups of tools, on the task.

Within one goal set a goal's motion recurs once per tool (tba/evaluation/scoring.py,
motion_clusters), so every interval resamples and every test flips whole motions.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from tba.evaluation import stats
from tba.evaluation.scoring import motion_clusters


def planner_rows(table: pd.DataFrame) -> pd.DataFrame:
    """The planner's rows, one per (tool, goal), with their motion cluster."""
    p = table[table.method == "plan"]
    return p.assign(motion=motion_clusters(p)).set_index(["tool", "goal"]).sort_index()


def extractors(a: pd.DataFrame, b: pd.DataFrame, radius: float) -> dict[str, float]:
    """Planner success with extractor a's features minus b's on the same goals, within radius
    px: {diff, diff_lo, diff_hi, p} (cluster bootstrap; cluster sign-flip test)."""
    pa, pb = planner_rows(a), planner_rows(b)
    both = pa.index.intersection(pb.index)
    sa, sb = (pa.loc[both, "error_px"] <= radius).to_numpy(), (pb.loc[both, "error_px"] <= radius).to_numpy()
    p, lo, hi = stats.cluster_paired(sa, sb, pa.loc[both, "motion"].to_numpy())
    return {"diff": float(sa.mean() - sb.mean()), "diff_lo": lo, "diff_hi": hi, "p": p}


def tool_groups(table: pd.DataFrame, group: tuple[str, ...], reference: tuple[str, ...], radius: float,
                draws: int = 2000, seed: int = 0) -> dict[str, float]:
    """Planner success on `group`'s goals minus on `reference`'s, within radius px: {diff,
    diff_lo, diff_hi}, the interval a bootstrap over the motions both groups ran."""
    p = planner_rows(table).reset_index()
    p = p[p.tool.isin(group + reference)]
    hit = (p.error_px <= radius).to_numpy(float)
    ids, inv = np.unique(p.motion.to_numpy(), return_inverse=True)
    ing = p.tool.isin(group).to_numpy()
    # per motion: hits and goals of each group, so a resampled motion brings all its rows
    h = np.stack([np.bincount(inv, hit * m, len(ids)) for m in (ing, ~ing)])  # (2, C)
    n = np.stack([np.bincount(inv, m.astype(float), len(ids)) for m in (ing, ~ing)])  # (2, C)
    diff = h[0].sum() / n[0].sum() - h[1].sum() / n[1].sum()
    pick = np.random.default_rng(seed).integers(0, len(ids), size=(draws, len(ids)))
    boot = h[0][pick].sum(1) / n[0][pick].sum(1) - h[1][pick].sum(1) / n[1][pick].sum(1)
    return {"diff": float(diff), "diff_lo": float(np.quantile(boot, 0.025)), "diff_hi": float(np.quantile(boot, 0.975))}
