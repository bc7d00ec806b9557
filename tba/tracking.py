"""MLflow tracking: one run per stage execution (docs/method.md, "Tracking").

The store is checked before any work (an unreachable server fails within seconds, naming
its URI) and a new SQLite store is created under a file lock, so several processes started
at once on a fresh store all get their runs. Runs are made with an explicit MlflowClient rather than MLflow's process-global "active
run", so a stage that calls an upstream stage gets two independent runs. A run that
raises is marked FAILED (KILLED for Ctrl-C) before the error propagates. In a Hydra
multirun the `MultirunParent` callback opens a parent run and every stage run of the
sweep becomes its nested child.
"""

from __future__ import annotations

import atexit
import ctypes
import functools
import logging
import os
import re
import subprocess
import time
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Iterator, Optional

from hydra.experimental.callback import Callback
from omegaconf import DictConfig

from tba.config import flatten, to_container

PARENT_ENV = "TBA_PARENT_RUN_ID"  # how a multirun's parent run reaches its jobs
# MLflow's HTTP client otherwise retries a lost server for minutes before it says anything
os.environ.setdefault("MLFLOW_HTTP_REQUEST_MAX_RETRIES", "2")
os.environ.setdefault("MLFLOW_HTTP_REQUEST_TIMEOUT", "20")
SQL_SCHEMES = ("sqlite", "postgresql", "mysql", "mssql")
# MLflow's schema migrations on a new SQLite store are noise to a user
for _name in ("alembic", "mlflow.store.db.utils"):
    logging.getLogger(_name).setLevel(logging.WARNING)


@dataclass
class StageRun:
    client: "mlflow.MlflowClient"  # noqa: F821
    run_id: str
    experiment_id: str
    experiment: str
    uri: str


class Terminated(Exception):
    """The process was told to stop (SIGTERM: scancel, a time limit, kill). An Exception, not a
    BaseException, so that a launcher's job runner (submitit) records the job as failed rather
    than waiting for a result; the stage's runs are closed KILLED."""


def terminated(err: BaseException | None) -> bool:
    """Whether `err` is, or was raised while handling, a Terminated: a signal that lands inside
    an MLflow call comes back wrapped in an MlflowException."""
    seen = set()
    while err is not None and id(err) not in seen:
        if isinstance(err, (Terminated, KeyboardInterrupt)):
            return True
        # a signal that lands while ctypes converts a foreign call's argument (MuJoCo's) comes
        # back as an ArgumentError that keeps only the text: "argument 1: Terminated: ..."
        if isinstance(err, ctypes.ArgumentError) and f" {Terminated.__name__}: " in str(err):
            return True
        seen.add(id(err))
        err = err.__cause__ or err.__context__
    return False


class StoreError(Exception):
    """The tracking store cannot be read or written (not a database, a schema of another MLflow,
    locked past the retries): said in one line with the fix, as a bad config is."""


def _retry(fn, *args, attempts: int = 8, **kwargs):
    """SQLite admits one writer: a second process briefly sees 'database is locked' (8 tries,
    about 25 s in all, then a StoreError that says so)."""
    from mlflow.exceptions import MlflowException

    for i in range(attempts):
        try:
            return fn(*args, **kwargs)
        except MlflowException as err:
            if "locked" not in str(err).lower():
                raise
            if i == attempts - 1:
                raise StoreError(f"the MLflow store stayed locked through {attempts} tries over "
                                 f"{0.1 * (2**attempts - 1):.0f} s: another process holds a write on it (a "
                                 "crashed one, or a file system without locks, such as some network mounts); end "
                                 "it, or put the store on a local disk (tracking.uri=sqlite:///PATH.db)") from None
            time.sleep(0.1 * 2**i)


def _scheme(uri: str) -> str:
    return uri.split(":", 1)[0].split("+", 1)[0].lower() if "://" in uri else ""


def sqlite_path(uri: str) -> Optional[Path]:
    return Path(uri[len("sqlite:///"):]).expanduser().resolve() if uri.startswith("sqlite:///") else None


def check_store(tracking) -> None:
    """Fail fast, naming the URI, on a tracking store this run could not use."""
    from tba.config import ConfigError

    uri, scheme = tracking.uri, _scheme(tracking.uri)
    fix = "set tracking.uri=sqlite:///mlflow.db (or unset MLFLOW_TRACKING_URI)"
    if scheme in ("http", "https"):
        import requests

        try:
            requests.get(uri.rstrip("/") + "/health", timeout=5).raise_for_status()
        except requests.RequestException as err:
            raise ConfigError(f"the MLflow tracking server {uri} does not answer ({type(err).__name__}): start it "
                              f"(README, 'Tracking server') or {fix}") from None
    elif scheme == "sqlite":
        db = sqlite_path(uri)
        if db is None:
            raise ConfigError(f"tracking.uri={uri!r}: a SQLite store is written sqlite:///PATH")
        try:
            db.parent.mkdir(parents=True, exist_ok=True)
        except OSError as err:
            raise ConfigError(f"tracking.uri={uri!r}: cannot create {db.parent} ({err.strerror})") from None
        if db.exists():
            _client(uri)  # opens the store now: one that cannot be read is said before any work
    elif scheme not in SQL_SCHEMES:
        raise ConfigError(f"tracking.uri={uri!r} is not a store tba can use: MLflow 3 refuses file stores; "
                          f"use sqlite:///PATH.db or http://HOST:PORT, or {fix}")


@functools.lru_cache(maxsize=None)
def _client(uri: str) -> "mlflow.MlflowClient":  # noqa: F821
    """A client whose store exists. A new SQLite store is created (MLflow's schema migration)
    under a file lock: migrations racing in several processes corrupt each other."""
    import mlflow
    from filelock import FileLock

    db = sqlite_path(uri)
    if db is None:
        return mlflow.MlflowClient(tracking_uri=uri)
    try:
        with FileLock(str(db) + ".lock"):
            client = mlflow.MlflowClient(tracking_uri=uri)
            _retry(client.search_experiments, max_results=1)  # creates and migrates the schema
    except StoreError:
        raise
    except Exception as err:  # SQLAlchemy's and alembic's own, not MLflow's: said in one line
        raise StoreError(unreadable(uri, err)) from None
    return client


def known_revision(rev: str) -> bool:
    """Whether this MLflow has a migration to schema revision `rev` (its files are REV_name.py)."""
    from mlflow.store import db_migrations

    return any((Path(db_migrations.__file__).parent / "versions").glob(f"{rev}_*.py"))


def unreadable(uri: str, err: BaseException) -> str:
    """What is wrong with a store MLflow could not open, and the fix, in one line."""
    import mlflow

    text = " ".join(str(err).split())
    first = text.split(" [SQL:")[0]
    if "not a database" in text or "file is encrypted" in text:
        return (f"tracking.uri={uri}: the file is not an SQLite database ({first}); point tracking.uri at an "
                "MLflow store or a new file (sqlite:///mlflow.db), or move this file away")
    found = re.search(r"found version (\w+)", text)
    if found and not known_revision(found.group(1)):
        return (f"tracking.uri={uri}: the store was written by a newer MLflow than this {mlflow.__version__} (its "
                f"schema revision {found.group(1)} is not one this MLflow knows); install the MLflow that wrote "
                "it (pip install -U mlflow) or use another store")
    if "out-of-date database schema" in text:
        return (f"tracking.uri={uri}: the store's schema is older than MLflow {mlflow.__version__}'s; upgrade "
                f"it with `mlflow db upgrade {uri}` (back the file up first) or use another store")
    return f"tracking.uri={uri}: MLflow cannot open the store ({type(err).__name__}: {first[:300]})"


def client_for(tracking) -> "mlflow.MlflowClient":  # noqa: F821
    return _client(tracking.uri)


def artifact_location(tracking) -> Optional[str]:
    """Artifacts of a new experiment go beside the SQLite file unless configured."""
    if tracking.artifact_location:
        return Path(tracking.artifact_location).expanduser().resolve().as_uri()
    db = sqlite_path(tracking.uri)
    return (db.parent / "mlartifacts").as_uri() if db is not None else None


# MLflow 3's UI opens an experiment of no kind on its GenAI pages (traces, evaluations); this kind
# opens it on its runs table. A store made before tba set it gets it on first use.
EXPERIMENT_TAGS = {"mlflow.experimentKind": "custom_model_development",
                   "mlflow.note.content": "tba: one run per stage execution, nested under the run that needed it "
                                          "or its sweep's; docs/method.md, 'Tracking', says what each logs"}


def experiment_id(client, tracking) -> str:
    """The experiment's id, created if new (under the store's lock for SQLite), of EXPERIMENT_TAGS."""
    from contextlib import nullcontext

    from filelock import FileLock

    exp = _retry(client.get_experiment_by_name, tracking.experiment)
    if exp is not None:
        for key, value in EXPERIMENT_TAGS.items():
            if key not in exp.tags:  # a user's own note or kind stays
                _retry(client.set_experiment_tag, exp.experiment_id, key, value)
        return exp.experiment_id
    db = sqlite_path(tracking.uri)
    with FileLock(str(db) + ".lock") if db is not None else nullcontext():
        exp = _retry(client.get_experiment_by_name, tracking.experiment)
        if exp is not None:
            return exp.experiment_id
        try:
            return _retry(client.create_experiment, tracking.experiment,
                          artifact_location=artifact_location(tracking), tags=EXPERIMENT_TAGS)
        except Exception:  # another process (a server's other client) created it first
            exp = _retry(client.get_experiment_by_name, tracking.experiment)
            if exp is None:
                raise
            return exp.experiment_id


# What the product writes into tracked files itself: `make reproduce` ends by writing
# reports/paper/, and a run after it is no less of its commit for that (were it -dirty, the
# report over runs before and after would refuse them as two commits).
WRITTEN_BY_TBA = ("reports",)


def git_commit(here: Path | None = None) -> str:
    """HEAD of the checkout holding `here` (tba's own by default), -dirty when a tracked file
    outside WRITTEN_BY_TBA differs from it."""
    here = here or Path(__file__).resolve().parent
    outside = [f":(top,exclude){d}" for d in WRITTEN_BY_TBA]
    try:
        out = subprocess.run(["git", "-C", str(here), "rev-parse", "HEAD"], capture_output=True, text=True, timeout=5)
        dirty = subprocess.run(["git", "-C", str(here), "status", "--porcelain", "--untracked-files=no", "--",
                                *outside], capture_output=True, text=True, timeout=5)
    except (OSError, subprocess.SubprocessError):
        return "unknown"
    if out.returncode != 0:
        return "unknown"
    return out.stdout.strip() + ("-dirty" if dirty.stdout.strip() else "")


def hydra_context() -> dict[str, str]:
    """The command line behind a run: Hydra's task overrides and group choices (absent when
    a config was composed outside a Hydra app, as in the tests)."""
    import json

    from hydra.core.hydra_config import HydraConfig

    if not HydraConfig.initialized():
        return {}
    hc = HydraConfig.get()
    choices = {k: v for k, v in hc.runtime.choices.items() if not k.startswith("hydra") and v is not None}
    return {"tba.overrides": " ".join(hc.overrides.task)[:5000], "tba.choices": json.dumps(choices, sort_keys=True),
            **({"tba.scale": str(choices["scale"])} if "scale" in choices else {})}


def run_tags(cfg: DictConfig) -> dict[str, str]:
    """What a report selects runs by: seed, feature extractor, experiment, command line."""
    kind = cfg.features.kind
    tags = {"tba.seed": str(cfg.seed), "tba.features": str(getattr(kind, "value", kind))}
    if cfg.get("experiment_name"):
        tags["tba.experiment"] = str(cfg.experiment_name)
    return {**tags, **hydra_context()}


def end_abandoned(client, exp_id: str, entry: Path) -> list[str]:
    """Mark KILLED every run still RUNNING on cache entry `entry`, and return their ids.

    Call it holding the entry's lock: every process that opens a run on an entry holds that
    lock until the run ends, so a RUNNING one found under it belongs to a process that died
    without closing it (killed with -9, out of memory)."""
    where = str(entry.resolve())
    if "'" in where:  # not expressible in MLflow's filter syntax; such runs stay as they are
        return []
    runs = _retry(client.search_runs, [exp_id], f"tags.`tba.entry` = '{where}' and attributes.status = 'RUNNING'")
    for r in runs:
        _retry(client.set_tag, r.info.run_id, "tba.error", "its process ended without closing the run (killed?)")
        _retry(client.set_terminated, r.info.run_id, "KILLED")
    return [r.info.run_id for r in runs]


@contextmanager
def stage_run(cfg: DictConfig, stage: str, cache_key: str, tool: Optional[str] = None,
              run_name: Optional[str] = None, parent: Optional[str] = None,
              entry: Optional[Path] = None) -> Iterator[StageRun]:
    """Open an MLflow run for one stage execution; close it FINISHED, FAILED or KILLED.

    The run is nested under `parent` (the run of a stage that needed this one), else under
    the multirun's parent when there is one. `entry`: the cache entry whose lock the caller
    holds; runs on it that a dead process left RUNNING are marked KILLED first."""
    from mlflow.entities import Param

    client = client_for(cfg.tracking)
    exp_id = experiment_id(client, cfg.tracking)
    tags = {"tba.stage": stage, "tba.cache_key": cache_key, "tba.git_commit": git_commit(), **run_tags(cfg)}
    if entry is not None:
        end_abandoned(client, exp_id, entry)
        tags["tba.entry"] = str(entry.resolve())
    if tool is not None:
        tags["tba.tool"] = tool
    parent = parent or os.environ.get(PARENT_ENV)
    if parent:
        tags["mlflow.parentRunId"] = parent
    name = run_name or (f"{stage}-{tool}" if tool else stage)
    run = _retry(client.create_run, exp_id, tags=tags, run_name=name)
    run_id = run.info.run_id
    sr = StageRun(client, run_id, exp_id, cfg.tracking.experiment, cfg.tracking.uri)
    start = os.times()
    try:
        params = [Param(k, v[:6000]) for k, v in sorted(flatten(to_container(cfg)).items())]
        for i in range(0, len(params), 100):  # MLflow takes at most 100 params per batch
            _retry(client.log_batch, run_id, params=params[i:i + 100])
        yield sr
    except BaseException as err:
        if terminated(err):
            _retry(client.set_terminated, run_id, "KILLED")
            raise
        _retry(client.set_tag, run_id, "tba.error", f"{type(err).__name__}: {err}"[:5000])
        _retry(client.set_terminated, run_id, "FAILED")
        raise
    # CPU seconds beside the wall time of the run: comparable across busy and idle machines.
    # Worker processes count once they have ended (a pool's workers, at its shutdown).
    end = os.times()
    cpu = sum(b - a for a, b in zip(start[:4], end[:4]))
    log_metrics(sr, {"run.cpu_seconds": cpu, "run.wall_seconds": end.elapsed - start.elapsed})
    _retry(client.set_terminated, run_id, "FINISHED")


# Every run logs these MLflow metrics whatever its stage says (its own cost)
ALWAYS = ("run.cpu_seconds", "run.wall_seconds")
METRICS_TABLE = "metrics.csv"  # every metric of a run, headline or not: an artifact at its root


def headline(metrics: dict[str, float], patterns: tuple[str, ...], tools: set[str]) -> dict[str, float]:
    """The metrics a run logs as MLflow metrics: those matching one of the stage's HEADLINE
    patterns (fnmatch) that break nothing down by tool (no name component is a tool's; the
    aggregates `.all`, `.trained`, `.heldout`, `.unseen` stay). The rest, the full grids, go to
    the run's METRICS_TABLE only, so the UI's charts and compare view show a few dozen names."""
    from fnmatch import fnmatchcase

    def per_tool(name: str) -> bool:
        return any(part in tools for part in name.split(".")[1:])

    return {k: v for k, v in metrics.items()
            if k in ALWAYS or (not per_tool(k) and any(fnmatchcase(k, p) for p in patterns))}


def log_table(sr: StageRun, metrics: dict[str, float]) -> None:
    """Every metric of the run as METRICS_TABLE (name, value), which the UI shows as a table and
    the report reads (tba/report/runs.py)."""
    text = "name,value\n" + "".join(f"{k},{float(v)!r}\n" for k, v in sorted(metrics.items()))
    _retry(sr.client.log_text, sr.run_id, text, METRICS_TABLE)
    set_tag(sr, "tba.metrics_table", METRICS_TABLE)


def read_table(path: str | Path) -> dict[str, float]:
    import csv

    with open(path, newline="") as f:
        return {row["name"]: float(row["value"]) for row in csv.DictReader(f)}


def run_metrics(client, run_id: str) -> dict[str, float]:
    """Every metric of a run: its metrics table where it has one, else its MLflow metrics.
    `tracking.run_metrics(mlflow.MlflowClient(URI), RUN_ID)` outside tba alike."""
    import tempfile

    run = _retry(client.get_run, run_id)
    if run.data.tags.get("tba.metrics_table") != METRICS_TABLE:
        return dict(run.data.metrics)
    with tempfile.TemporaryDirectory() as tmp:
        return {**run.data.metrics, **read_table(client.download_artifacts(run_id, METRICS_TABLE, tmp))}


def log_inputs(sr: StageRun, inputs: list[tuple[str, str, str, Path]]) -> None:
    """The upstream results a run consumed, as MLflow datasets (the run page's "Datasets used"):
    each (label, name, cache key, cache entry) with its cache key as digest, so two runs that
    read one babbling show one dataset, and its entry as source."""
    import json

    from mlflow.entities import Dataset, DatasetInput, InputTag

    datasets = [DatasetInput(Dataset(name=name, digest=key, source_type="local",
                                     source=json.dumps({"uri": entry.resolve().as_uri()})),
                             tags=[InputTag("mlflow.data.context", label)])
                for label, name, key, entry in inputs]
    if datasets:
        _retry(sr.client.log_inputs, sr.run_id, datasets=datasets)


def log_torch_model(sr: StageRun, model, name: str) -> None:
    """`model` (a torch module of tba's) as an MLflow PyTorch model at the run's artifact path
    `name`: `mlflow.pytorch.load_model("runs:/RUN_ID/NAME")` gives it back (with tba installed,
    whose classes it is pickled as: load only models of a store you trust, as any pickle)."""
    import tempfile

    import mlflow.pytorch
    import torch

    pytorch_log = logging.getLogger("mlflow.pytorch")
    level = pytorch_log.level
    with tempfile.TemporaryDirectory() as tmp:
        # requirements named: inferring them would load the model in a subprocess (seconds)
        # pickled, not traced (MLflow's pt2 traces forward on an example; a body steps through time);
        # MLflow's warning that a pickle runs code when loaded is said here, once, not on every body
        pytorch_log.setLevel(logging.ERROR)
        try:
            mlflow.pytorch.save_model(model, Path(tmp) / name, pip_requirements=[f"torch=={torch.__version__}"],
                                      serialization_format="pickle")
        finally:
            pytorch_log.setLevel(level)
        log_artifacts(sr, Path(tmp) / name, name)


def log_metrics(sr: StageRun, metrics: dict[str, float], step: int = 0) -> None:
    from mlflow.entities import Metric

    now = int(time.time() * 1000)
    batch = [Metric(k, float(v), now, step) for k, v in metrics.items()]
    for i in range(0, len(batch), 1000):
        _retry(sr.client.log_batch, sr.run_id, metrics=batch[i:i + 1000])


def log_curve(sr: StageRun, curve: list[dict], prefix: str, fields: tuple[str, ...]) -> None:
    """A learning curve [{step, field: value, ...}] as step metrics PREFIX.FIELD."""
    from mlflow.entities import Metric

    now = int(time.time() * 1000)
    batch = [Metric(f"{prefix}.{k}", float(row[k]), now, int(row["step"])) for row in curve for k in fields if k in row]
    for i in range(0, len(batch), 1000):
        _retry(sr.client.log_batch, sr.run_id, metrics=batch[i:i + 1000])


def set_tag(sr: StageRun, key: str, value: str) -> None:
    _retry(sr.client.set_tag, sr.run_id, key, value)


def log_artifact(sr: StageRun, path: str | Path, artifact_path: Optional[str] = None) -> None:
    _retry(sr.client.log_artifact, sr.run_id, str(path), artifact_path)


def log_artifacts(sr: StageRun, folder: str | Path, artifact_path: Optional[str] = None) -> None:
    """Every file under `folder`, in its layout, at the run's `artifact_path`: one call."""
    _retry(sr.client.log_artifacts, sr.run_id, str(folder), artifact_path)


def describe(sr: StageRun) -> str:
    return f"run {sr.run_id} in experiment '{sr.experiment}' at {sr.uri}"


class MultirunParent(Callback):
    """Hydra callback: a parent MLflow run around a multirun, its jobs nested inside it."""

    def __init__(self) -> None:
        self._run = None
        self._client = None
        self._closed = False

    def on_multirun_start(self, config: DictConfig, **kwargs) -> None:
        self._client = client_for(config.tracking)
        exp_id = experiment_id(self._client, config.tracking)
        sweep = " ".join(config.hydra.overrides.task) if "hydra" in config else ""
        self._run = _retry(self._client.create_run, exp_id, run_name=f"multirun {config.stage}",
                           tags={"tba.stage": config.stage, "tba.multirun": "parent",
                                 "tba.sweep": sweep[:5000], "tba.git_commit": git_commit()})
        os.environ[PARENT_ENV] = self._run.info.run_id
        # a sweep that dies (a failed job, sys.exit, Ctrl-C) never reaches on_multirun_end
        atexit.register(self._close, "FAILED")

    def _close(self, status: str) -> None:
        if self._run is not None and not self._closed:
            self._closed = True
            _retry(self._client.set_terminated, self._run.info.run_id, status)
        os.environ.pop(PARENT_ENV, None)

    def on_job_end(self, config: DictConfig, job_return, **kwargs) -> None:
        from hydra.core.utils import JobStatus

        if job_return.status != JobStatus.FAILED:
            return
        stop = terminated(job_return._return_value)
        self._close("KILLED" if stop else "FAILED")
        # Hydra's own launcher goes on to the next job after a failed one; told to stop, the sweep
        # stops (a launcher with jobs in other processes, SLURM's or joblib's, stops its own jobs)
        if stop and str(config.hydra.launcher.get("_target_", "")).endswith(".BasicLauncher"):
            print(f"[sweep] stopped: {job_return._return_value}; the jobs after job "
                  f"{int(config.hydra.job.num) + 1} were not started", flush=True)
            raise SystemExit(143)

    def on_multirun_end(self, config: DictConfig, **kwargs) -> None:
        self._close("FINISHED")
