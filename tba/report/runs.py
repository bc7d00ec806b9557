"""Which MLflow runs a report is built from: one finished run per (experiment, extractor,
seed), read with `mlflow.search_runs` into pandas and nothing else.

A job of a sweep (`tba experiment=fig17 features=som seed=1`) leaves one *primary* run,
whose `tba.stage` tag is the stage the job asked for, and nested runs for every upstream
stage it ran or reused. The primary run carries the figure's metrics and artifacts; the
nested ones carry the time each stage took.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

from tba.config import ConfigError
from tba.experiments import PAPER


@dataclass
class Selection:
    primary: pd.DataFrame  # one row per (experiment, features, seed): the newest FINISHED primary run
    runs: pd.DataFrame  # every run of the store's experiment (for nesting and stage times)
    seeds: list[int]
    commits: list[str]
    scale: str
    missing: list[str] = field(default_factory=list)  # "fig17 features=som seed=2: ..." per absent run
    notes: list[str] = field(default_factory=list)  # older duplicates ignored, mixed commits allowed, ...

    def run(self, experiment: str, features: str, seed: int) -> pd.Series | None:
        sel = self.primary[(self.primary.experiment == experiment) & (self.primary.features == features)
                           & (self.primary.seed == seed)]
        return None if sel.empty else sel.iloc[0]


def search(client, experiment: str) -> pd.DataFrame:
    """Every run of the MLflow experiment, with the columns a report keys on."""
    import mlflow

    exp = client.get_experiment_by_name(experiment)
    if exp is None:
        raise ConfigError(f"the MLflow store {client.tracking_uri} has no experiment {experiment!r}: run the "
                          f"experiments first (make reproduce), or set tracking.experiment / MLFLOW_TRACKING_URI")
    before = mlflow.get_tracking_uri()
    mlflow.set_tracking_uri(client.tracking_uri)  # search_runs reads the global store, not the client's
    try:
        df = mlflow.search_runs([exp.experiment_id], max_results=100_000, output_format="pandas")
    finally:
        mlflow.set_tracking_uri(before)
    if df.empty:
        return df
    df = with_tables(client, df)
    for col in ("tags.tba.experiment", "tags.tba.stage", "tags.tba.features", "tags.tba.seed", "tags.tba.scale",
                "tags.tba.git_commit", "tags.tba.cache_hit", "tags.tba.cache_key", "tags.mlflow.parentRunId",
                "tags.tba.overrides", "params.stage"):
        if col not in df:
            df[col] = None
    df["experiment"] = df["tags.tba.experiment"]
    df["features"] = df["tags.tba.features"]
    df["seed"] = pd.to_numeric(df["tags.tba.seed"], errors="coerce")
    df["scale"] = df["tags.tba.scale"].fillna("unknown")
    df["commit"] = df["tags.tba.git_commit"].fillna("unknown")
    df["seconds"] = (df.end_time - df.start_time).dt.total_seconds()
    df["cpu_seconds"] = df["metrics.run.cpu_seconds"] if "metrics.run.cpu_seconds" in df else np.nan
    df["primary"] = df["tags.tba.stage"].notna() & (df["tags.tba.stage"] == df["params.stage"])
    return df


def with_tables(client, df: pd.DataFrame) -> pd.DataFrame:
    """df with every metric of each run's metrics table (tracking.METRICS_TABLE: the full grids,
    which the run logs as MLflow metrics only in part) as its `metrics.NAME` columns; a run
    without a table keeps the metrics it logged."""
    import tempfile
    from concurrent.futures import ThreadPoolExecutor

    from tba.tracking import METRICS_TABLE, read_table

    tag = "tags.tba.metrics_table"
    ids = list(df.run_id[df[tag] == METRICS_TABLE]) if tag in df else []
    if not ids:
        return df
    with tempfile.TemporaryDirectory() as tmp:
        def table(run_id: str) -> pd.Series:
            got = read_table(client.download_artifacts(run_id, METRICS_TABLE, str(Path(tmp) / run_id)))
            return pd.Series(got).add_prefix("metrics.")

        with ThreadPoolExecutor(8) as pool:  # a tracking server answers one request at a time per connection
            full = pd.DataFrame(dict(zip(ids, pool.map(table, ids)))).T
    cols = [c for c in df if c.startswith("metrics.")]
    logged = df.set_index("run_id")[cols]
    merged = full.reindex(logged.index).combine_first(logged).reindex(logged.index)
    return pd.concat([df.drop(columns=cols).reset_index(drop=True), merged.reset_index(drop=True)], axis=1)


def select(df: pd.DataFrame, report) -> Selection:
    """The report's runs; refuses (ConfigError, naming the fix) runs of several commits or
    scales unless told which, and names every (experiment, features, seed) without a run."""
    known = sorted(PAPER)
    unknown = [e for e in report.experiments if e not in PAPER]
    if unknown:
        raise ConfigError(f"report.experiments: {', '.join(unknown)} not reportable; known: {', '.join(known)}")
    if df.empty:
        raise ConfigError("the MLflow experiment holds no runs: run the experiments first (make reproduce)")
    cand = df[df.primary & df.experiment.isin(report.experiments)]
    if report.commit:
        cand = cand[cand.commit.str.startswith(report.commit)]
        if cand.empty:
            raise ConfigError(f"report.commit={report.commit}: no run of that commit; the store has "
                              f"{', '.join(sorted(df.commit.dropna().unique()))}")
    if report.scale:
        cand = cand[cand.scale == report.scale]
    if report.seeds is not None:
        cand = cand[cand.seed.isin(list(report.seeds))]
    if cand.empty:
        raise ConfigError(f"no run of the experiments {', '.join(report.experiments)}"
                          f"{' at scale ' + report.scale if report.scale else ''} in the store: run them first")
    scales = sorted(cand.scale.unique())
    if len(scales) > 1:
        raise ConfigError(f"the runs are of several scales ({', '.join(scales)}): choose one with report.scale=...")
    notes = []
    finished = cand[cand.status == "FINISHED"]
    commits = sorted(finished.commit.unique())
    if len(commits) > 1:
        counts = ", ".join(f"{c} ({(finished.commit == c).sum()} runs)" for c in commits)
        if not report.allow_mixed_commits:
            raise ConfigError(f"the runs are of several commits: {counts}; choose one with report.commit=COMMIT "
                              f"or report over all with report.allow_mixed_commits=true")
        notes.append(f"runs of several commits, mixed on request (report.allow_mixed_commits): {counts}")
    seeds = sorted(int(s) for s in (report.seeds if report.seeds is not None else cand.seed.dropna().unique()))
    rows, missing = [], []
    for exp in report.experiments:
        for feat in PAPER[exp].features:
            for seed in seeds:
                match = cand[(cand.experiment == exp) & (cand.features == feat) & (cand.seed == seed)]
                done = match[match.status == "FINISHED"].sort_values("start_time", ascending=False)
                if done.empty:
                    why = (f"only {', '.join(f'{s} {i}' for s, i in zip(match.status, match.run_id))}"
                           if len(match) else "no run")
                    missing.append(f"{exp} features={feat} seed={seed}: {why} "
                                   f"(tba experiment={exp} features={feat} seed={seed} scale={scales[0]})")
                    continue
                if len(done) > 1:
                    notes.append(f"{exp} features={feat} seed={seed}: the newest of {len(done)} finished runs "
                                 f"({done.run_id.iloc[0]}) is used")
                rows.append(done.iloc[0])
    primary = pd.DataFrame(rows).reset_index(drop=True) if rows else cand.iloc[:0]
    return Selection(primary, df, seeds, sorted(primary.commit.unique()), scales[0], missing, notes)


def descendants(runs: pd.DataFrame, run_id: str, children: dict[str, list[str]]) -> pd.DataFrame:
    """The runs nested (at any depth) under `run_id`; `children` maps a run to its own."""
    out, todo = [], list(children.get(run_id, []))
    while todo:
        r = todo.pop()
        out.append(r)
        todo.extend(children.get(r, []))
    return runs[runs.run_id.isin(out)]


def jobs(df: pd.DataFrame, experiment: str, scale: str) -> list[tuple[pd.Series, pd.DataFrame]]:
    """(primary run, the job's runs: the primary and every run nested under it) of each finished
    job of `experiment` at `scale`: a sweep's jobs, one per parameter setting and seed."""
    if df.empty or "tags.tba.experiment" not in df:
        return []
    primary = df[(df["tags.tba.experiment"] == experiment) & df.primary & (df.status == "FINISHED") & (df.scale == scale)]
    children = df.groupby("tags.mlflow.parentRunId").run_id.apply(list).to_dict()
    return [(p, pd.concat([df[df.run_id == p.run_id], descendants(df, p.run_id, children)])) for _, p in primary.iterrows()]


def commit_label(run: pd.Series) -> str:
    """The run's commit, 12 characters, with -dirty kept (a sweep across commits shows it)."""
    commit = str(run.commit)
    return commit[:12] + ("-dirty" if commit.endswith("-dirty") else "")


def stages_of(runs: pd.DataFrame) -> list[str]:
    """The stages these runs ran, upstream first (in the order their runs ended: a stage's run
    ends after those of the upstream stages it ran)."""
    done = runs[runs["tags.tba.stage"].notna()].sort_values("end_time")
    return list(dict.fromkeys(done["tags.tba.stage"]))


def computed_seconds(df: pd.DataFrame, job: pd.DataFrame, stage: str) -> tuple[float, float]:
    """(wall, CPU) seconds the runs of `job` for `stage` computed, their nested runs' time taken
    off (a stage's run holds its upstream's when it ran them); NaN when every one was a cache hit."""
    cold = job[(job["tags.tba.stage"] == stage) & (job["tags.tba.cache_hit"] != "true")]
    if cold.empty:
        return np.nan, np.nan
    nested = lambda col: np.array([df.loc[df["tags.mlflow.parentRunId"] == r, col].sum() for r in cold.run_id], float)  # noqa: E731
    wall = (cold.seconds.to_numpy(float) - nested("seconds")).clip(min=0)
    cpu = cold.cpu_seconds.to_numpy(float) - nested("cpu_seconds")
    return float(wall.sum()), (float(np.nansum(cpu.clip(min=0))) if np.isfinite(cpu).any() else np.nan)


def makers(runs: pd.DataFrame) -> dict[tuple[str, str], pd.Series]:
    """(stage, cache key) -> the newest finished run that computed that entry (not a cache hit)."""
    cold = runs[(runs["tags.tba.cache_hit"] != "true") & (runs.status == "FINISHED")].sort_values("start_time")
    return {(r["tags.tba.stage"], r["tags.tba.cache_key"]): r for _, r in cold.iterrows()}


def used(runs: pd.DataFrame, run_id: str, children: dict[str, list[str]],
         computed_by: dict[tuple[str, str], pd.Series]) -> list[pd.Series]:
    """The runs under `run_id` (itself included) and, where a stage was a cache hit, the runs of
    the one that computed it: a hit logs no runs for the stages under it."""
    by_id = runs.set_index("run_id", drop=False)
    out, todo, visited = [], [run_id], set()
    while todo:
        r = by_id.loc[todo.pop()]
        if r.run_id in visited:
            continue
        visited.add(r.run_id)
        out.append(r)
        todo.extend(children.get(r.run_id, []))
        maker = computed_by.get((r["tags.tba.stage"], r["tags.tba.cache_key"]))
        if r["tags.tba.cache_hit"] == "true" and maker is not None:
            todo.append(maker.run_id)
    return out


def stage_runs(df: pd.DataFrame, primaries: pd.DataFrame) -> dict[str, dict[str, pd.Series]]:
    """Per primary run id, stage -> the run of that stage (its metrics) the job used: its own,
    or, when a stage above it was a cache hit, the one under the run that computed that hit."""
    children = df.groupby("tags.mlflow.parentRunId").run_id.apply(list).to_dict()
    computed_by = makers(df)
    out = {}
    for pid in primaries.run_id:
        found: dict[str, pd.Series] = {}
        for r in used(df, pid, children, computed_by):
            found.setdefault(r["tags.tba.stage"], r)
        out[pid] = found
    return out


def stage_times(sel: Selection) -> pd.DataFrame:
    """Per seed, one row per stage entry its jobs used (stage, cache key): the seconds and CPU
    seconds the run that computed it took (its own run less its nested runs'), whichever job or
    commit that run belonged to, so a report over runs that reused a cache still shows what a
    cold cache costs; `reused` when none of these jobs computed it. Job rows (stage "job") hold
    each job's own run time."""
    runs = sel.runs
    child_time = runs.groupby("tags.mlflow.parentRunId").seconds.sum()
    child_cpu = runs.groupby("tags.mlflow.parentRunId").cpu_seconds.sum(min_count=1)
    children = runs.groupby("tags.mlflow.parentRunId").run_id.apply(list).to_dict()
    computed_by = makers(runs)

    def own(r) -> tuple[float, float]:
        return (max(r.seconds - child_time.get(r.run_id, 0.0), 0.0),
                max(r.cpu_seconds - np.nan_to_num(child_cpu.get(r.run_id, 0.0)), 0.0))

    ours = set(sel.primary.run_id).union(*(set(descendants(runs, r, children).run_id) for r in sel.primary.run_id))
    rows, seen = [], set()
    for _, p in sel.primary.iterrows():
        rows.append({"seed": int(p.seed), "job": f"{p.experiment} {p.features}", "stage": "job", "features": p.features,
                     "reused": False, "seconds": p.seconds, "cpu_seconds": p.cpu_seconds, "run_id": p.run_id})
        for r in used(runs, p.run_id, children, computed_by):
            entry = (int(p.seed), r["tags.tba.stage"], r["tags.tba.cache_key"])
            maker = computed_by.get(entry[1:])
            if entry in seen or maker is None:  # counted, or computed by no finished run in the store
                continue
            seen.add(entry)
            seconds, cpu = own(maker)
            rows.append({"seed": entry[0], "job": f"{p.experiment} {p.features}", "stage": entry[1],
                         "features": r.features, "reused": maker.run_id not in ours, "seconds": seconds,
                         "cpu_seconds": cpu, "run_id": maker.run_id})
    return pd.DataFrame(rows)

