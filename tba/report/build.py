"""The report's files, built from a selection of MLflow runs (tba/report/runs.py): the
paper's figures drawn or copied from the runs' artifacts, the numbers, the claims, the
stage times, the studies the store holds and the README (tba/stages/report.py swaps the
finished folder in)."""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import pandas as pd

from tba import artifacts
from tba.experiments import section_of
from tba.report import claims as cl
from tba.report import figures as rf
from tba.report import findings
from tba.report import own_tools, studies, study
from tba.report import runs as rr
from tba.report.readme import readme
from tba.report.sections import Downloads, configs_yaml

# artifact images of each experiment's first-seed run shown as they are: (experiment,
# features, artifact path, file in the report)
IMAGES = [("fig10_12", "som", "figures/som_reference_vectors.png", "fig10_som_reference_vectors.png"),
          *[("fig10_12", f, f"figures/recon_{t}.png", f"fig11_recon_{f}_{t}.png")
            for f in ("dnn", "som") for t in ("T", "L")],
          *[("fig17", "dnn", f"figures/fig18_21_filmstrip_{t}.png", f"fig18_21_filmstrip_{t}.png")  # Fig. 17's goals
            for t in cl.TOOLS],
          *[("fig18_22", "dnn", f"figures/fig22_untrained_start_{t}.png", f"fig22_untrained_start_{t}.png")
            for t in ("T", "L", "Y")],
          ("fig17", "dnn", "figures/replan_recovery.png", "fig17_replan_recovery.png"),
          ("fig23", "dnn", "figures/fig23_trajectories.png", "fig23_trajectories.png")]
# images only a run that tried a method draws: the metric the run must hold for the image to be
# looked for (absent, the image is left out without a note; present and the image missing,
# e.g. no goal recovered, the missing artifact is noted like any other)
NEEDS = {"fig17_replan_recovery.png": "metrics.eval.replan.success.all.r2"}


def shown_in(experiment: str, name: str) -> str:
    """The section an image goes in: the filmstrips, drawn from Fig. 17's run, are Figs 18-21."""
    return "fig18_22" if name.startswith("fig18_21") else experiment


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
        every = {s: pd.read_csv(download(r.run_id, "tables/pb.csv")) for s in sel.seeds
                 if (r := sel.run("fig15_16", "dnn", s)) is not None}
        draw("fig15_16", "fig16_pb_centroids.png", rf.pb_centroids, every)
        draw("fig15_16", "fig15_16_pb_variance.png", rf.pb_variance, nums, cl.PAPER_PB_VARIANCE)
    curve17 = pd.concat([rf.curves(sel.primary, e.name) for e in section_of("fig17").experiments], ignore_index=True)
    if not curve17.empty:
        draw("fig17", "fig17_success_vs_radius.png", rf.success_vs_radius, curve17,
             f"Fig. 17: success against radius, mean over seeds {sel.seeds} "
             "(band: the planner's 95 % interval over seeds)")
        draw("fig17", "fig17_success_per_tool.png", rf.success_per_tool, curve17,
             f"Fig. 17 per tool: the planner, mean over seeds {sel.seeds}")
        artifacts.write_text(out / "fig17_curves.csv", curve17.to_csv(index=False))
    draw("fig18_22", "fig22_methods.png", rf.methods_at, nums, "fig18_22", (cl.SMALL_R, cl.LARGE_R),
         "untrained start: success per method")
    copied = []
    for e, feat, path, name in IMAGES:
        r = sel.run(e, feat, first)
        if r is None or (name in NEEDS and pd.isna(r.get(NEEDS[name]))):
            continue
        try:
            shutil.copyfile(download(r.run_id, path), figs / name)
        except Exception as err:  # an artifact the run never logged is named, not fatal
            sel.notes.append(f"{e} {feat} seed {first}: artifact {path} unavailable ({type(err).__name__})")
            continue
        drawn[shown_in(e, name)].append(name)
        copied.append(name)
    times = rr.stage_times(sel)
    held = studies.held(sel.runs, sel.scale)  # the sweeps' studies the store holds runs of
    for s, t in held:
        study.write_files(s, out, figs, t)
    own = own_tools.table(sel, nums)  # tools of the user's own, when their runs are in the store
    if not own.empty:
        artifacts.write_text(out / "own_tools.csv", own.to_csv(index=False))
    artifacts.write_text(out / "configs.yaml", configs_yaml(sel))
    artifacts.write_text(out / "numbers.csv", nums.to_csv(index=False))
    artifacts.write_text(out / "summary.csv", summ.to_csv(index=False))
    artifacts.write_text(out / "claims.csv", claims.to_csv(index=False))
    artifacts.write_text(out / "stage_times.csv", times.to_csv(index=False))
    dest = Path(cfg.report.root).expanduser().resolve() / cfg.report.name  # where the folder is swapped in
    present = {t for t in findings.LINKS_OUT.values() if Path(os.path.normpath(dest / t)).exists()}
    first_section = findings.section(nums, claims, present)
    artifacts.write_text(out / "README.md", readme(cfg, sel, nums, claims, times, drawn, held, own, first_section))
    return {"claims": claims, "numbers": nums, "figures": drawn}
