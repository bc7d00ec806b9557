"""What one of the sweeps' studies writes: a study is a module with EXPERIMENT, TITLE, INTRO
(what a row holds, for a reader), table(runs, scale), figure(path, table) and summary(table);
this writes its csv, figure and README section, and is the command each study runs as
(`python -m tba.report.NAME`). The registry of studies is tba/report/studies.py.
"""

from __future__ import annotations

from pathlib import Path
from types import ModuleType

import pandas as pd

from tba import artifacts
from tba.report import runs as rr
from tba.report.text import md_table, store_name


def with_kept_rows(study: ModuleType, csv: Path, t: pd.DataFrame) -> tuple[pd.DataFrame, int]:
    """t with the rows of an earlier table (csv) whose runs it lacks: a study grows over
    sessions whose stores are gone, each row keeping its run id and commit. A study's CONDITION
    (columns naming what a row ran, e.g. a recipe on its features) rerun here replaces every
    earlier row of it, all seeds: a rerun is the current code's, and the earlier rows of that
    name may be of what the name meant before (a changed default). (table, rows kept)"""
    if not csv.exists():
        return t, 0
    old = pd.read_csv(csv)
    keep = old[~old.run_id.isin(t.run_id)] if not t.empty else old
    condition = list(getattr(study, "CONDITION", ()))
    if condition and not t.empty:
        rerun = pd.MultiIndex.from_frame(t[condition].astype(str))
        keep = keep[~pd.MultiIndex.from_frame(keep[condition].astype(str)).isin(rerun)]
    if keep.empty:
        return t, 0
    merged = pd.concat([t, keep], ignore_index=True) if not t.empty else keep.reset_index(drop=True)
    return (study.order(merged) if hasattr(study, "order") else merged), len(keep)


def write_files(study: ModuleType, out: Path, figs: Path, t: pd.DataFrame) -> None:
    artifacts.write_text(out / f"{study.EXPERIMENT}.csv", t.to_csv(index=False))
    study.figure(figs / f"{study.EXPERIMENT}.png", t)


def section(study: ModuleType, t: pd.DataFrame, level: str = "##") -> list[str]:
    """The study's part of a README: its title, what a row holds, its figure and summary table."""
    name = study.EXPERIMENT
    return [f"{level} {study.TITLE} (sweeps/{name}.yaml)\n", f"{study.INTRO} Per run: `{name}.csv`.\n",
            f"![{name}.png](figures/{name}.png)\n", md_table(study.summary(t)), ""]


def main(argv: list[str] | None, study: ModuleType) -> None:
    """`python -m tba.report.NAME [--scale paper] [--out reports/NAME] [--experiment tba]`: the
    study alone, from the store ($MLFLOW_TRACKING_URI, else sqlite:///mlflow.db); says what to
    run when the store holds none of its runs."""
    import argparse
    import os

    import mlflow

    from tba.config import ConfigError

    name = study.EXPERIMENT
    ap = argparse.ArgumentParser(description=f"{study.TITLE}: the {name} sweep's table, figure and README")
    ap.add_argument("--scale", default="paper")
    ap.add_argument("--out", default=f"reports/{name}")
    ap.add_argument("--experiment", default="tba", help="the MLflow experiment")
    ap.add_argument("--fresh", action="store_true",
                    help=f"drop the rows of the existing {name}.csv whose runs this store does not hold")
    args = ap.parse_args(argv)
    uri = os.environ.get("MLFLOW_TRACKING_URI", "sqlite:///mlflow.db")
    out = Path(args.out)
    t = study.table(rr.search(mlflow.MlflowClient(uri), args.experiment), args.scale)
    t, kept = (t, 0) if args.fresh else with_kept_rows(study, out / f"{name}.csv", t)
    if t.empty:
        raise SystemExit(str(ConfigError(f"the store {store_name(uri)} holds no finished {name} run at scale "
                                         f"{args.scale}: run `tba -m --config-dir sweeps --config-name {name} "
                                         f"scale={args.scale}` first")))
    (out / "figures").mkdir(parents=True, exist_ok=True)
    write_files(study, out, out / "figures", t)
    commits = ", ".join(sorted(set(t.commit)))
    earlier = f" ({kept} of them kept from the previous `{name}.csv`, runs of stores not read here)" if kept else ""
    head = [f"# {study.TITLE}\n", f"The `{name}` sweep at scale `{args.scale}`, read from the MLflow store "
            f"`{store_name(uri)}`: {len(t)} runs{earlier}, commits {commits}.\n"]
    artifacts.write_text(out / "README.md", "\n".join(head + section(study, t)[1:]))
    print(f"{name}: {out / 'README.md'} ({len(t)} runs)")
