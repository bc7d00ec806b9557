"""Tools of a user's own (a YAML file in their config directory, `tool=rake
hydra.searchpath=[file://...]`) in the report: every finished evaluate run of the report's
scale that scored a tool the project does not ship, with the PB it planned with and its
success, beside the worst shipped unseen tool's success on the same seed (the bar a new
tool is held to)."""

from __future__ import annotations

import re

import numpy as np
import pandas as pd

from tba.report import claims as cl
from tba.report.text import md_table

SUCCESS = re.compile(r"^metrics\.eval\.success\.(\w+)\.r4$")


def table(sel, nums: pd.DataFrame) -> pd.DataFrame:
    """One row per (tool, seed) of a tool outside cl.TOOLS: its newest evaluate run."""
    runs = sel.runs
    ev = runs[runs.primary & (runs["tags.tba.stage"] == "evaluate") & (runs.status == "FINISHED")
              & (runs.scale == sel.scale)].sort_values("start_time", ascending=False)
    rows, seen = [], set()
    for _, run in ev.iterrows():
        for col, value in run.items():
            m = SUCCESS.match(str(col))
            if not m or m.group(1) in cl.TOOLS or m.group(1) == "all" or pd.isna(value):
                continue
            tool, seed = m.group(1), int(run.seed)
            if (tool, seed) in seen:
                continue
            seen.add((tool, seed))
            rows.append({"tool": tool, "seed": seed, "goals": int(run[f"metrics.eval.goals.{tool}"]),
                         "success r2": run.get(f"metrics.eval.success.{tool}.r2", np.nan), "success r4": value,
                         "worst shipped unseen r4": _worst_unseen(nums, seed), "PB": _pb(runs, run.run_id, tool),
                         "run id": run.run_id, "commit": str(run.commit)[:12]})
    return pd.DataFrame(rows)


def _worst_unseen(nums: pd.DataFrame, seed: int) -> float:
    f = nums[(nums.figure == "fig17") & (nums.features == "dnn") & (nums.seed == seed)
             & nums.quantity.isin([f"plan.success.{t}.{cl.LARGE_R}" for t in cl.UNSEEN])]
    return float(f.value.min()) if len(f) else np.nan


def _pb(runs: pd.DataFrame, parent: str, tool: str) -> str:
    """The PB the run's generate stage planned with (logged as generate.pb.<tool>.<i>)."""
    gen = runs[(runs["tags.mlflow.parentRunId"] == parent) & (runs["tags.tba.stage"] == "generate")]
    if gen.empty:
        return "-"
    cols = sorted((c for c in gen.columns if c.startswith(f"metrics.generate.pb.{tool}.")),
                  key=lambda c: int(c.rsplit(".", 1)[1]))
    values = gen.iloc[0][cols].dropna()
    return "(" + ", ".join(f"{v:.2f}" for v in values) + ")" if len(values) else "-"


def section(t: pd.DataFrame) -> list[str]:
    if t.empty:
        return []
    shown = t.assign(**{c: t[c].map(lambda x: f"{100 * x:.0f} %" if np.isfinite(x) else "-")
                        for c in ("success r2", "success r4", "worst shipped unseen r4")})
    return ["## Tools of your own\n",
            "Evaluate runs in the store that scored a tool this project does not ship (a YAML file in a config "
            "directory of the user's, README \"A new tool is one YAML file\"): the PB recognised for it and the "
            "planner's success, beside the worst shipped unseen tool's (L, J, Y, C; fig17, DNN, same seed).\n",
            md_table(shown), ""]
