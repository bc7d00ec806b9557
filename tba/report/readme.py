"""The report's README: the summary first (tba/report/findings.py), the claims table, then a
section per figure with its images, numbers, claims and runs, the sweeps' studies the store
holds (tba/report/studies.py), and stage times."""

from __future__ import annotations

import datetime as dt

import pandas as pd

from tba.experiments import SECTIONS, TASKS
from tba.report import own_tools, study
from tba.report import runs as rr
from tba.report.sections import paired_table, quantity_table, runs_table, times_section, variance_table, wilson_table
from tba.report.text import md_table, store_name


def readme(cfg, sel: rr.Selection, nums: pd.DataFrame, claims: pd.DataFrame, times: pd.DataFrame,
           drawn: dict[str, list[str]], held: list, own: pd.DataFrame, summary: list[str]) -> str:
    r = cfg.report
    commits = ", ".join(sel.commits) or "none"
    parts = [f"# Report `{r.name}`: Takahashi et al. (2015) reproduced\n",
             f"Built by `tba stage=report` on {dt.date.today().isoformat()} from the MLflow store "
             f"`{store_name(cfg.tracking.uri)}` (experiment `{cfg.tracking.experiment}`) alone: {len(sel.primary)} runs of "
             f"commit {commits}, scale `{sel.scale}`, seeds {sel.seeds} (independent replicates of the whole "
             f"pipeline, babbling included). Every number is the mean over seeds with its 95 % interval over seeds "
             f"in brackets (Student-t on the scale where the quantity is unbounded, so a rate's stays in 0-100 %); "
             f"success rates also carry, per seed, their 95 % interval over goals (clustered by motion). "
             f"`numbers.csv` holds every number with the run id and the metric it came from, "
             f"`configs.yaml` the configs of the runs (the values they share, then each run's own).\n"]
    if len(sel.commits) > 1:
        parts.append(f"**These runs are of several commits ({commits}), mixed on request.**\n")
    if r.note:
        parts.append(f"Note from whoever built this report: {r.note}\n")
    parts += summary
    parts += ["## The paper's claims here\n", "Each claim with the threshold and the test that decide it; "
              "`claims.csv` holds the same table.\n",
              md_table(claims[["figure", "claim", "paper", "here", "threshold", "test", "holds"]]), ""]
    if sel.missing:
        parts += ["## Missing runs\n", "These experiment x extractor x seed combinations have no finished run, so "
                  "the numbers above omit them:\n", *[f"- {m}" for m in sel.missing], ""]
    for section in SECTIONS:
        exps = [e.name for e in section.experiments]
        if not any(e in cfg.report.experiments for e in exps):
            continue
        parts += [f"## {section.title}\n", section.shows + "\n"]
        for e in exps:
            parts += [f"![{name}](figures/{name})\n" for name in drawn.get(e, [])]
        for e in exps:
            if e in TASKS:
                parts += [f"**{e}**: success over all goals, mean over seeds (95 % interval)\n",
                          quantity_table(nums, e, pct=True, select=lambda q: ".success.all." in q),
                          "", f"**{e}**: per seed, 95 % interval over goals (a cluster bootstrap over the goals' motions, "
                          f"which recur once per tool; Wilson's for runs made before it)\n", wilson_table(sel, e), ""]
                if e == "fig18_22":
                    parts += ["**fig18_22**: no motion against the planner on the same goals (a cluster sign-flip "
                              "test over the goals' motions; Holm over the run's comparisons)\n",
                              paired_table(nums, e, "none"), ""]
                if e == "fig17":
                    parts += ["**fig17**: the planner per tool\n",
                              quantity_table(nums, e, pct=True, select=lambda q: q.startswith("plan.success.")
                                             and ".all." not in q), ""]
                    if (nums.quantity.str.startswith("compare.replan.") & (nums.figure == e)).any():
                        parts += ["**fig17, beyond the paper**: re-planning from what the camera sees (`replan`) "
                                  "against the paper's blind plan on the same goals (a cluster sign-flip test over "
                                  "the goals' motions; Holm over the run's comparisons)\n",
                                  paired_table(nums, e, "replan"), ""]
            elif e == "fig15_16":
                parts += [variance_table(nums), "", quantity_table(nums, e, select=lambda q: not q.startswith("variance")), ""]
            else:
                parts += [f"**{e}**\n", quantity_table(nums, e), ""]
        c = claims[claims.figure.isin(exps)]
        if len(c):
            parts += ["Claims:\n", *[f"- {row.claim}: **{row.holds}** ({row.here})" for row in c.itertuples()], ""]
        parts += ["Runs:\n", runs_table(sel, exps), ""]
    for s, t in held:  # (study module, its table): tba/report/studies.py
        parts += study.section(s, t)
    parts += own_tools.section(own)
    parts += ["## Wall-clock time per stage\n",
              "Minutes each stage spent computing, per seed: every stage entry the seed's jobs used, once, with the "
              "time of the run that computed it (its own run less the runs nested in it), also where these jobs "
              "found it in the cache and another run (of another job or commit) had computed it; and the jobs' own "
              "run times. Targets: one seed in at most 15 minutes, three in 45, from a cold cache on 2 cores.\n",
              times_section(times, sel.seeds), ""]
    if sel.notes:
        parts += ["## Notes\n", *[f"- {n}" for n in sel.notes], ""]
    return "\n".join(parts)
