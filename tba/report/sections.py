"""The report's markdown sections and artifact downloads (tba/stages/report.py puts them
together): quantity tables with per-seed values, Wilson tables, the runs behind each
experiment, stage times, the configs of the runs and the PB variances."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pandas as pd

from tba.report import claims as cl
from tba.report import runs as rr
from tba.report.text import md_table, store_name


class Downloads:
    """MLflow artifacts fetched once each into a scratch folder."""

    def __init__(self, uri: str, root: Path) -> None:
        self.uri, self.root, self.got = uri, root, {}

    def __call__(self, run_id: str, path: str) -> Path:
        import mlflow

        os.environ.setdefault("MLFLOW_ENABLE_ARTIFACTS_PROGRESS_BAR", "false")
        if (run_id, path) not in self.got:
            dst = self.root / run_id
            dst.mkdir(parents=True, exist_ok=True)
            self.got[run_id, path] = Path(mlflow.artifacts.download_artifacts(
                run_id=run_id, artifact_path=path, dst_path=str(dst), tracking_uri=self.uri))
        return self.got[run_id, path]


def quantity_table(nums: pd.DataFrame, figure: str, pct: bool = False, select=None) -> str:
    """A figure's numbers: mean (95 % interval over seeds, inside the quantity's range) and the
    per-seed values, a column per extractor."""
    f = nums[nums.figure == figure]
    if select is not None and not f.empty:
        f = f[f.quantity.map(select).astype(bool)]
    rows = []
    for q, g in f.groupby("quantity", sort=False):
        row = {"quantity": q}
        for feat, h in g.groupby("features", sort=False):
            h = h.sort_values("seed")
            per = " / ".join((f"{100 * v:.0f} %" if pct else f"{v:.4g}") for v in h.value)
            row[feat.upper()] = f"{cl.fmt(h.set_index('seed').value.rename(q), pct=pct, digits=4)}; seeds: {per}"
        rows.append(row)
    return md_table(pd.DataFrame(rows).fillna("-")) if rows else "_no runs_\n"


def wilson_table(sel: rr.Selection, experiment: str, radii=(cl.SMALL_R, cl.LARGE_R)) -> str:
    """Success per seed with its 95 % interval over goals: the cluster bootstrap over the goals'
    motions (each recurs once per tool) where the run has it, else Wilson's (.lo/.hi)."""
    rows = []
    for m in cl.METHODS:
        for r in radii:
            if not (sel.primary[sel.primary.experiment == experiment].get(f"metrics.{cl.metric_prefix(m)}.success.all.{r}",
                                                                           pd.Series(dtype=float)).notna().any()):
                continue  # a method these runs did not try
            row = {"method": m, "R (px)": r[1:]}
            for _, run in sel.primary[sel.primary.experiment == experiment].sort_values(["features", "seed"]).iterrows():
                k = f"metrics.{cl.metric_prefix(m)}.success.all.{r}"
                if k in run and pd.notna(run[k]):
                    lo, hi = (k + ".cluster_lo", k + ".cluster_hi") if pd.notna(run.get(k + ".cluster_lo")) else \
                        (k + ".lo", k + ".hi")
                    row[f"{run.features.upper()} seed {int(run.seed)}"] = \
                        f"{100 * run[k]:.0f} % ({100 * run[lo]:.0f}-{100 * run[hi]:.0f})"
            rows.append(row)
    return md_table(pd.DataFrame(rows).fillna("-"))


def paired_table(nums: pd.DataFrame, experiment: str, method: str) -> str:
    """`method` against the planner on the same goals, per seed and radius: the difference in
    success (method - plan, points) with its cluster-bootstrap 95 % interval, raw and Holm p."""
    f = nums[(nums.figure == experiment) & nums.quantity.str.startswith(f"compare.{method}.all.")]
    if f.empty:
        return "_no runs_\n"
    f = f.assign(radius=f.quantity.str.split(".").str[3], stat=f.quantity.str.split(".").str[4])
    rows = []
    for (feat, seed, r), g in f.groupby(["features", "seed", "radius"], sort=True):
        x = g.set_index("stat").value
        rows.append({"features": feat.upper(), "seed": int(seed), "R (px)": r[1:],
                     f"{method} - plan (points)": f"{-100 * x.get('diff', np.nan):+.0f} "
                                                 f"({-100 * x.get('diff_hi', np.nan):+.0f}..{-100 * x.get('diff_lo', np.nan):+.0f})",
                     "p": f"{x.get('p', np.nan):.2g}", "p (Holm)": f"{x.get('p_holm', np.nan):.2g}"})
    return md_table(pd.DataFrame(rows))


def runs_table(sel: rr.Selection, experiments: list[str]) -> str:
    p = sel.primary[sel.primary.experiment.isin(experiments)].sort_values(["experiment", "features", "seed"])
    if p.empty:
        return "_no runs_\n"
    return md_table(pd.DataFrame({"experiment": p.experiment, "features": p.features, "seed": p.seed.astype(int),
                                  "run id": p.run_id, "commit": p.commit.str[:12],
                                  "command line": p["tags.tba.overrides"].fillna("(composed, not a command line)"),
                                  "minutes": (p.seconds / 60).round(1)}))


def times_section(times: pd.DataFrame, seeds: list[int]) -> str:
    if times.empty:
        return "_no runs_\n"
    stages = times[times.stage != "job"]
    per = stages.pivot_table(index=["stage", "features"], columns="seed", values="seconds", aggfunc="sum").fillna(0)
    per = (per / 60).round(1)
    per.columns = [f"seed {c} (min)" for c in per.columns]
    # CPU minutes (every process of the stage) beside the wall time: a busy machine's wall
    # time grows, its CPU time does not
    per["CPU, mean over seeds (min)"] = (stages.groupby(["stage", "features"]).cpu_seconds.sum(min_count=1)
                                        / 60 / max(len(seeds), 1)).round(1)
    stage_order = ["babble", "features", "body", "tools", "generate", "evaluate"]
    per = per.reset_index().sort_values("stage", key=lambda s: s.map({n: i for i, n in enumerate(stage_order)}))
    work = stages.groupby("seed").seconds.sum() / 60
    elsewhere = stages[stages.reused].groupby("seed").seconds.sum() / 60
    jobs = times[times.stage == "job"].groupby("seed").seconds.sum() / 60
    lines = [md_table(per), "",
             "| seed | every stage, computed once (min) | of it computed by runs outside this report (min) "
             "| this report's jobs (min) |", "|---|---|---|---|"]
    lines += [f"| {s} | {work.get(s, np.nan):.1f} | {elsewhere.get(s, 0.0):.1f} | {jobs.get(s, np.nan):.1f} |"
              for s in seeds]
    lines.append(f"| all {len(seeds)} | {work.sum():.1f} | {elsewhere.sum():.1f} | {jobs.sum():.1f} |")
    if len(work):
        one = work.iloc[0]
        lines += ["", f"One seed (seed {work.index[0]}): {one:.0f} minutes of stage work against the target of 15: "
                      f"{'met' if one <= 15 else 'missed'}. All {len(work)} seeds: {work.sum():.0f} minutes against "
                      f"{15 * len(work)}: {'met' if work.sum() <= 15 * len(work) else 'missed'}. (Stage work is "
                      "summed; `make reproduce` runs two jobs at a time, so its wall time is less: its log "
                      "prints each seed's.)"]
    return "\n".join(lines) + "\n"


def _portable(key: str, value):
    """A param as a reader elsewhere can use it: where this machine kept its cache and its
    store is named, not located (the store as the README names it, a path by its last part)."""
    if key == "tracking.uri":
        return store_name(str(value))
    return Path(str(value)).name if key.startswith("paths.") else value


def configs_yaml(sel: rr.Selection) -> str:
    """The configs behind the report, from the runs' params (the flattened config): the
    values every run shares once, then each run's own."""
    import yaml

    p = sel.primary
    cols = sorted(c for c in p.columns if c.startswith("params.") and p[c].notna().any())
    common = {c[len("params."):]: _portable(c[len("params."):], p[c].iloc[0])
              for c in cols if p[c].nunique(dropna=False) == 1}
    own = {f"{r.experiment} {r.features} seed {int(r.seed)} ({r.run_id})":
           {c[len("params."):]: _portable(c[len("params."):], r[c])
            for c in cols if c[len("params."):] not in common and pd.notna(r[c])}
           for _, r in p.sort_values(["experiment", "features", "seed"]).iterrows()}
    return yaml.safe_dump({"common": common, "per_run": own}, sort_keys=False, width=120)


def variance_table(nums: pd.DataFrame) -> str:
    rows = []
    for t in cl.TOOLS:
        v = nums[(nums.figure == "fig15_16") & (nums.quantity == f"variance.{t}")].sort_values("seed")
        rows.append({"tool": t, "how": "trained" if t in cl.TRAINED else "recognised",
                     "paper": f"{cl.PAPER_PB_VARIANCE[t]:.2f}",
                     "here": cl.fmt(v.set_index("seed").value.rename(f"variance.{t}"), digits=3),
                     "per seed": " / ".join(f"{x:.3g}" for x in v.value)})
    return md_table(pd.DataFrame(rows))
