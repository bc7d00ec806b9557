"""Stage `report`: the paper's figures and claims, rebuilt from the MLflow store alone.

    tba stage=report report.name=paper                 # -> reports/paper/README.md
    tba stage=report report.commit=cac087b report.seeds=[0,1]

It reads runs, metrics, params, tags and artifacts through MLflow (tba/report/runs.py);
nothing comes from the cache or from memory, so any past sweep can be re-reported. Runs of
several commits or scales are refused unless chosen (report.commit, report.scale) or
mixed on request (report.allow_mixed_commits); every experiment x extractor x seed without
a finished run is named in the report. The folder is written whole and then swapped in, so
a failed build leaves the previous report as it was.
"""

from __future__ import annotations

import datetime as dt
import os
import shutil
import tempfile
from pathlib import Path
from typing import Optional

import numpy as np
import pandas as pd

from tba import artifacts, tracking
from tba.report import babble_amount as ba
from tba.report import claims as cl
from tba.report import figures as rf
from tba.report import runs as rr
from tba.report.text import md_table, store_name
from tba.validate import validate

STAGE = "report"
# artifact images of each experiment's first-seed run shown as they are: (experiment,
# features, artifact path, file in the report)
IMAGES = [("fig10_12", "som", "figures/som_reference_vectors.png", "fig10_som_reference_vectors.png"),
          *[("fig10_12", f, f"figures/recon_{t}.png", f"fig11_recon_{f}_{t}.png")
            for f in ("dnn", "som") for t in ("T", "L")],
          *[("fig17", "dnn", f"figures/fig18_21_filmstrip_{t}.png", f"fig18_21_filmstrip_{t}.png")
            for t in cl.TOOLS],
          *[("fig18_22", "dnn", f"figures/fig22_untrained_start_{t}.png", f"fig22_untrained_start_{t}.png")
            for t in ("T", "L", "Y")],
          ("fig23", "dnn", "figures/fig23_trajectories.png", "fig23_trajectories.png")]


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


# --------------------------------------------------------------------------- markdown helpers
def quantity_table(nums: pd.DataFrame, figure: str, pct: bool = False, select=None) -> str:
    """A figure's numbers: mean (95 % interval) over seeds and the per-seed values, a column per extractor."""
    f = nums[nums.figure == figure]
    if select is not None and not f.empty:
        f = f[f.quantity.map(select).astype(bool)]
    rows = []
    for q, g in f.groupby("quantity", sort=False):
        row = {"quantity": q}
        for feat, h in g.groupby("features", sort=False):
            h = h.sort_values("seed")
            per = " / ".join((f"{100 * v:.0f} %" if pct else f"{v:.4g}") for v in h.value)
            row[feat.upper()] = f"{cl.fmt(h.set_index('seed').value, pct=pct, digits=4)}; seeds: {per}"
        rows.append(row)
    return md_table(pd.DataFrame(rows).fillna("-")) if rows else "_no runs_\n"


def wilson_table(sel: rr.Selection, experiment: str, radii=(cl.SMALL_R, cl.LARGE_R)) -> str:
    """Success per seed with its 95 % interval over goals: the cluster bootstrap over the goals'
    motions (each recurs once per tool) where the run has it, else Wilson's (.lo/.hi)."""
    rows = []
    for m in cl.METHODS:
        for r in radii:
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
    cold = times[~times.cache_hit]
    per = cold.pivot_table(index=["stage", "features"], columns="seed", values="seconds", aggfunc="sum").fillna(0)
    per = (per / 60).round(1)
    per.columns = [f"seed {c} (min)" for c in per.columns]
    # CPU minutes (every process of the stage) beside the wall time: a busy machine's wall
    # time grows, its CPU time does not
    per["CPU, mean over seeds (min)"] = (cold.groupby(["stage", "features"]).cpu_seconds.sum(min_count=1)
                                        / 60 / max(len(seeds), 1)).round(1)
    stage_order = ["babble", "features", "body", "tools", "generate", "evaluate"]
    per = per.reset_index().sort_values("stage", key=lambda s: s.map({n: i for i, n in enumerate(stage_order)}))
    total = times.groupby("seed").job_seconds.sum() / 60
    reuse = times[times.cache_hit].groupby("seed").seconds.sum() / 60
    lines = [md_table(per),
             "", "| seed | all jobs (min) | of which reusing cached stages (min) |", "|---|---|---|"]
    lines += [f"| {s} | {total.get(s, np.nan):.1f} | {reuse.get(s, 0.0):.1f} |" for s in seeds]
    lines.append(f"| all {len(seeds)} | {total.sum():.1f} | {reuse.sum():.1f} |")
    if len(total):
        one = total.iloc[0]
        lines += ["", f"One seed (seed {total.index[0]}): {one:.0f} minutes against the target of 15: "
                      f"{'met' if one <= 15 else 'missed'}. All {len(total)} seeds: {total.sum():.0f} minutes against "
                      f"{15 * len(total)}: {'met' if total.sum() <= 15 * len(total) else 'missed'}."]
    return "\n".join(lines) + "\n"


# --------------------------------------------------------------------------- the report
SECTIONS = [  # (experiments, title, what the paper's figure shows)
    (["fig10_12"], "Figs 10-12: feature extraction, SOM vs DNN",
     "SOM reference vectors (Fig. 10), DNN and SOM reconstructions of held-out images (Fig. 11, here of a trained "
     "and an unseen tool), and reconstruction error and the moved object's position from the features, each beside "
     "its trivial baseline (Fig. 12)."),
    (["fig13", "fig14"], "Figs 13-14: PB space with all babbling vs contact-only babbling",
     "PCA of the trained tools' PB (bare hand, I, T), from all babbling sequences (Fig. 13) and from those in which "
     "hand or tool touched the object (Fig. 14). Silhouette: 1 separated clusters, 0 overlap; the shuffled-tools "
     "silhouette is its chance level."),
    (["fig15_16"], "Figs 15-16: PB of trained and recognised tools",
     "PB of every sequence, trained tools fitted and unseen tools (L, J, Y, C) recognised with the weights fixed, "
     "and the tools' centroids; the paper's variance table beside this project's."),
    (["fig17"], "Fig. 17: success against radius",
     "Share of goals whose object ends within R px of the goal's position, the planner beside its baselines "
     "(no motion, random shooting with the learned model at 1x and 10x the planner's rollouts, the nearest training "
     "motion, a simulator oracle, the goal's own motion replayed), DNN and SOM features side by side."),
    (["fig18_22"], "Figs 18-22: example motions, and from an untrained start",
     "Goal, predicted and executed frames for each tool (Figs 18-21, from fig17's DNN run), and goals whose object "
     "starts 4 cm outside every start the training babbling used (Fig. 22)."),
    (["fig23"], "Fig. 23: generated against training trajectories",
     "Generated joint trajectories beside their nearest training trajectories and the distribution of that "
     "distance."),
]


def build(cfg, sel: rr.Selection, out: Path, download: Downloads) -> dict:
    """Write the report's files into `out`; returns what the stage prints and logs."""
    figs = out / "figures"
    figs.mkdir(parents=True)
    nums = cl.numbers(sel, download)
    summ = cl.summary(nums)
    claims = cl.claims(nums)
    have = set(sel.primary.experiment)
    first = min(sel.seeds) if sel.seeds else None
    drawn: dict[str, list[str]] = {e: [] for e in cfg.report.experiments}

    def draw(experiment: str, name: str, fn, *args) -> None:
        if experiment in have:
            fn(figs / name, *args)
            drawn[experiment].append(name)

    draw("fig10_12", "fig12_features.png", rf.features, nums)
    pb_tables = {}
    for e, label in (("fig13", "all babbling (Fig. 13)"), ("fig14", "contact-only babbling (Fig. 14)"),
                     ("fig15_16", "trained and recognised tools (Fig. 15)")):
        r = sel.run(e, "dnn", first)
        if r is not None:
            pb_tables[e] = (label, pd.read_csv(download(r.run_id, "tables/pb.csv")))
    if "fig13" in pb_tables or "fig14" in pb_tables:
        pair = {label: t[t.role != "unseen"] for e, (label, t) in pb_tables.items() if e in ("fig13", "fig14")}
        draw("fig13" if "fig13" in pb_tables else "fig14", "fig13_14_pb_pca.png", rf.pb_scatter, pair,
             f"PB of the trained tools, seed {first}")
    if "fig15_16" in pb_tables:
        draw("fig15_16", "fig15_pb_all_tools.png", rf.pb_scatter, {pb_tables["fig15_16"][0]: pb_tables["fig15_16"][1]},
             f"PB of trained and recognised tools, seed {first}")
        draw("fig15_16", "fig16_pb_variance.png", rf.pb_variance, nums, cl.PAPER_PB_VARIANCE)
    curve17 = rf.curves(sel.primary, "fig17")
    if not curve17.empty:
        draw("fig17", "fig17_success_vs_radius.png", rf.success_vs_radius, curve17,
             f"success vs radius, mean over seeds {sel.seeds} (bands: 95 % interval over seeds)")
        artifacts.write_text(out / "fig17_curves.csv", curve17.to_csv(index=False))
    draw("fig18_22", "fig22_methods.png", rf.methods_at, nums, "fig18_22", (cl.SMALL_R, cl.LARGE_R),
         "untrained start: success per method")
    copied = []
    for e, feat, path, name in IMAGES:
        r = sel.run(e, feat, first)
        if r is None:
            continue
        try:
            shutil.copyfile(download(r.run_id, path), figs / name)
        except Exception as err:  # an artifact the run never logged is named, not fatal
            sel.notes.append(f"{e} {feat} seed {first}: artifact {path} unavailable ({type(err).__name__})")
            continue
        drawn[e].append(name)
        copied.append(name)
    times = rr.stage_times(sel)
    amount = ba.table(sel.runs, sel.scale)
    if not amount.empty:  # the babble_amount sweep, when the store holds it
        artifacts.write_text(out / "babble_amount.csv", amount.to_csv(index=False))
        ba.figure(figs / "babble_amount.png", amount)
    artifacts.write_text(out / "configs.yaml", configs_yaml(sel))
    artifacts.write_text(out / "numbers.csv", nums.to_csv(index=False))
    artifacts.write_text(out / "summary.csv", summ.to_csv(index=False))
    artifacts.write_text(out / "claims.csv", claims.to_csv(index=False))
    artifacts.write_text(out / "stage_times.csv", times.to_csv(index=False))
    artifacts.write_text(out / "README.md", readme(cfg, sel, nums, claims, times, drawn, amount))
    return {"claims": claims, "numbers": nums, "figures": drawn}


def readme(cfg, sel: rr.Selection, nums: pd.DataFrame, claims: pd.DataFrame, times: pd.DataFrame,
           drawn: dict[str, list[str]], amount: pd.DataFrame) -> str:
    r = cfg.report
    commits = ", ".join(sel.commits) or "none"
    parts = [f"# Report `{r.name}`: Takahashi et al. (2015) reproduced\n",
             f"Built by `tba stage=report` on {dt.date.today().isoformat()} from the MLflow store "
             f"`{store_name(cfg.tracking.uri)}` (experiment `{cfg.tracking.experiment}`) alone: {len(sel.primary)} runs of "
             f"commit {commits}, scale `{sel.scale}`, seeds {sel.seeds} (independent replicates of the whole "
             f"pipeline, babbling included). Every number is the mean over seeds with its Student-t 95 % interval "
             f"in brackets; success rates also carry, per seed, their 95 % interval over goals (clustered by motion). "
             f"`numbers.csv` holds every number with the run id and the metric it came from, "
             f"`configs.yaml` the configs of the runs (the values they share, then each run's own).\n"]
    if len(sel.commits) > 1:
        parts.append(f"**These runs are of several commits ({commits}), mixed on request.**\n")
    if r.note:
        parts.append(f"Note from whoever built this report: {r.note}\n")
    parts += ["## The paper's claims here\n", md_table(claims[["figure", "claim", "paper", "here", "holds"]]), ""]
    if sel.missing:
        parts += ["## Missing runs\n", "These experiment x extractor x seed combinations have no finished run, so "
                  "the numbers above omit them:\n", *[f"- {m}" for m in sel.missing], ""]
    for exps, title, what in SECTIONS:
        if not any(e in cfg.report.experiments for e in exps):
            continue
        parts += [f"## {title}\n", what + "\n"]
        for e in exps:
            parts += [f"![{name}](figures/{name})\n" for name in drawn.get(e, [])]
        for e in exps:
            if e in ("fig17", "fig18_22"):
                parts += [f"**{e}**: success over all goals, mean over seeds (95 % interval)\n",
                          quantity_table(nums, e, pct=True, select=lambda q: ".success.all." in q),
                          "", f"**{e}**: per seed, 95 % interval over goals (a cluster bootstrap over the goals' motions, "
                          f"which recur once per tool; Wilson's for runs made before it)\n", wilson_table(sel, e), ""]
                if e == "fig17":
                    parts += ["**fig17**: the planner per tool\n",
                              quantity_table(nums, e, pct=True, select=lambda q: q.startswith("plan.success.")
                                             and ".all." not in q), ""]
            elif e == "fig15_16":
                parts += [variance_table(nums), "", quantity_table(nums, e, select=lambda q: not q.startswith("variance")), ""]
            else:
                parts += [f"**{e}**\n", quantity_table(nums, e), ""]
        c = claims[claims.figure.isin(exps)]
        if len(c):
            parts += ["Claims:\n", *[f"- {row.claim}: **{row.holds}** ({row.here})" for row in c.itertuples()], ""]
        parts += ["Runs:\n", runs_table(sel, exps), ""]
    if not amount.empty:
        parts += ["## How much babbling the body needs (sweeps/babble_amount.yaml)\n",
                  "The body learnt from each amount of bare-hand babbling, everything else fixed: the forward "
                  "model's median final object error (joints given) on held-out body motions and on the goal "
                  "episodes, each beside the object staying where it started, "
                  "the paper's planner and the nearest training motion at 2 and 4 px, and the minutes the body and "
                  "evaluate stages computed. Per run: `babble_amount.csv`.\n",
                  "![babble_amount.png](figures/babble_amount.png)\n", md_table(ba.summary(amount)), ""]
    parts += ["## Wall-clock time per stage\n",
              "Minutes each stage spent computing (cache misses; a stage's own run less the runs nested in it), per "
              "seed, and each seed's whole time (every job's run, cache hits included). Targets: one seed in at most 15 "
              "minutes, three in 45, from a cold cache on 2 cores.\n", times_section(times, sel.seeds), ""]
    if sel.notes:
        parts += ["## Notes\n", *[f"- {n}" for n in sel.notes], ""]
    return "\n".join(parts)


def configs_yaml(sel: rr.Selection) -> str:
    """The configs behind the report, from the runs' params (the flattened config): the
    values every run shares once, then each run's own."""
    import yaml

    p = sel.primary
    cols = sorted(c for c in p.columns if c.startswith("params.") and p[c].notna().any())
    common = {c[len("params."):]: p[c].iloc[0] for c in cols if p[c].nunique(dropna=False) == 1}
    own = {f"{r.experiment} {r.features} seed {int(r.seed)} ({r.run_id})":
           {c[len("params."):]: r[c] for c in cols if c[len("params."):] not in common and pd.notna(r[c])}
           for _, r in p.sort_values(["experiment", "features", "seed"]).iterrows()}
    return yaml.safe_dump({"common": common, "per_run": own}, sort_keys=False, width=120)


def variance_table(nums: pd.DataFrame) -> str:
    rows = []
    for t in cl.TOOLS:
        v = nums[(nums.figure == "fig15_16") & (nums.quantity == f"variance.{t}")].sort_values("seed")
        rows.append({"tool": t, "how": "trained" if t in cl.TRAINED else "recognised",
                     "paper": f"{cl.PAPER_PB_VARIANCE[t]:.2f}",
                     "here": cl.fmt(v.set_index("seed").value, digits=3),
                     "per seed": " / ".join(f"{x:.3g}" for x in v.value)})
    return md_table(pd.DataFrame(rows))


def _swap_in(tmp: Path, dest: Path) -> None:
    """Replace `dest` by the finished `tmp` (a rename each: never half a report)."""
    old = dest.with_name(f".{dest.name}.old-{os.getpid()}")
    if dest.exists():
        dest.rename(old)
    tmp.rename(dest)
    shutil.rmtree(old, ignore_errors=True)


def run(cfg, quiet: bool = False, parent: Optional[str] = None) -> dict:
    validate(cfg)
    client = tracking.client_for(cfg.tracking)
    df = rr.search(client, cfg.tracking.experiment)
    sel = rr.select(df, cfg.report)
    dest = Path(cfg.report.root).expanduser().resolve() / cfg.report.name
    dest.parent.mkdir(parents=True, exist_ok=True)
    with tracking.stage_run(cfg, STAGE, "", run_name=f"report {cfg.report.name}", parent=parent) as sr, \
            tempfile.TemporaryDirectory(prefix=".report-", dir=dest.parent) as scratch:
        tmp = Path(scratch) / cfg.report.name
        result = build(cfg, sel, tmp, Downloads(cfg.tracking.uri, Path(scratch) / "artifacts"))
        tracking.set_tag(sr, "tba.report_runs", " ".join(sel.primary.run_id)[:5000])
        for f in ("README.md", "claims.csv", "numbers.csv"):
            tracking.log_artifact(sr, tmp / f, "report")
        _swap_in(tmp, dest)
    result.update(selection=sel, path=dest)
    if not quiet:
        c = result["claims"]
        print(f"report: {dest / 'README.md'}: {len(sel.primary)} runs, seeds {sel.seeds}, commit "
              f"{', '.join(sel.commits)}; the paper's claims hold in {(c.holds == 'yes').sum()} of {len(c)} "
              f"(n/a {(c.holds == 'n/a').sum()})")
        for row in c.itertuples():
            print(f"  [{row.holds:>3}] {row.figure}: {row.claim}: {row.here}")
        for m in sel.missing:
            print(f"  missing: {m}")
        print(f"  MLflow     {tracking.describe(sr)}")
    return result
