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

import os
import shutil
import tempfile
from pathlib import Path

from tba import tracking
from tba.report import build
from tba.report import runs as rr
from tba.report.sections import Downloads
from tba.stages.stage import Uncached

STAGE = "report"
def _swap_in(tmp: Path, dest: Path) -> None:
    """Replace `dest` by the finished `tmp` (a rename each: never half a report)."""
    old = dest.with_name(f".{dest.name}.old-{os.getpid()}")
    if dest.exists():
        dest.rename(old)
    tmp.rename(dest)
    shutil.rmtree(old, ignore_errors=True)


def run(cfg, quiet: bool = False) -> dict:
    client = tracking.client_for(cfg.tracking)
    df = rr.search(client, cfg.tracking.experiment)
    sel = rr.select(df, cfg.report)
    dest = Path(cfg.report.root).expanduser().resolve() / cfg.report.name
    dest.parent.mkdir(parents=True, exist_ok=True)
    with tracking.stage_run(cfg, STAGE, "", run_name=f"report {cfg.report.name}") as sr, \
            tempfile.TemporaryDirectory(prefix=".report-", dir=dest.parent) as scratch:
        tmp = Path(scratch) / cfg.report.name
        result = build.build(cfg, sel, tmp, Downloads(cfg.tracking.uri, Path(scratch) / "artifacts"))
        tracking.set_tag(sr, "tba.report_runs", " ".join(sel.primary.run_id)[:5000])
        c = result["claims"]
        tracking.log_metrics(sr, {"report.claims_hold": (c.holds == "yes").sum(), "report.claims": len(c),
                                  "report.claims_tested": (c.holds != "n/a").sum(), "report.runs": len(sel.primary)})
        # the whole report, README, figures, claims, numbers and configs, as the run's artifacts
        # under report/, in the folder layout its README's links expect
        tracking.log_artifacts(sr, tmp, "report")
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


SPEC = Uncached(STAGE, run)
