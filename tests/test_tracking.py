"""Every stage execution is one MLflow run with params, tags, metrics, artifacts and an .rrd."""

from __future__ import annotations

import os
import socket
import subprocess
import sys
import time
from pathlib import Path

import mlflow
import pytest

from tba import pipeline, tracking
from tba.recording import entity_rows
from tba.sim import dataset
from tba.stages import babble as stage


@pytest.fixture
def finished(make_cfg):
    cfg = make_cfg("tool=T")
    result = pipeline.run("babble", cfg, quiet=True)
    client = mlflow.MlflowClient(tracking_uri=cfg.tracking.uri)
    return cfg, result, client, client.get_run(result.run_id)


def test_babble_run_logs_config_tags_and_metrics(finished):
    cfg, result, _, run = finished
    assert run.info.status == "FINISHED"
    tags = run.data.tags
    assert tags["tba.stage"] == "babble" and tags["tba.tool"] == "T"
    assert tags["tba.cache_key"] == result.cache_key
    head = subprocess.run(["git", "rev-parse", "HEAD"], cwd=Path(stage.__file__).parent, capture_output=True, text=True)
    expected = head.stdout.strip() if head.returncode == 0 else "unknown"
    assert tags["tba.git_commit"].removesuffix("-dirty") == expected
    params = run.data.params
    assert params["babble.samples"] == "10" and params["tool.name"] == "T" and params["seed"] == "0"
    assert params["scene.camera.width"] == "32"
    m = run.data.metrics
    for name in ("babble.frames_per_s", "babble.contact_fraction", "babble.moved_fraction"):
        assert name in m
    assert m["babble.frames"] == 40 and m["babble.frames_per_s"] > 0
    assert m == pytest.approx({**dataset.summarize(result.arrays), **{k: m[k] for k in m if k.startswith(
        ("babble.seconds", "babble.frames_per_s", "babble.workers", "babble.cm_per_px", "babble.tool_width_px",
         "run."))}})
    # the run's own cost: CPU beside wall time (this babbling ran in one process)
    assert 0 < m["run.cpu_seconds"] and 0 < m["run.wall_seconds"] >= m["babble.seconds"]
    # the camera's scale at the object, and the tool at least ~1.5 px wide there
    assert m["babble.cm_per_px"] < 3.8 and m["babble.tool_width_px"] >= 1.5


def test_babble_run_logs_contact_sheet_and_recording(finished):
    cfg, result, client, run = finished
    logged = {a.path for a in client.list_artifacts(run.info.run_id, "figures")}
    logged |= {a.path for a in client.list_artifacts(run.info.run_id, "recordings")}
    assert {"figures/contact_sheet_T.png", "recordings/babble_T.rrd"} <= logged
    local = client.download_artifacts(run.info.run_id, "recordings/babble_T.rrd")
    rows = entity_rows(local)
    frames = cfg.tracking.record_sequences * cfg.babble.samples
    assert rows["/camera/image"] == frames
    assert rows["/joints/elbow"] == frames and rows["/targets/wrist_yaw"] == frames
    assert rows["/scene/object"] == frames and rows["/scene/hand"] == frames
    assert rows["/scene/tool_1"] == frames and rows["/scene/desk"] >= 1
    png = client.download_artifacts(run.info.run_id, "figures/contact_sheet_T.png")
    with open(png, "rb") as f:
        assert f.read(8) == b"\x89PNG\r\n\x1a\n"


def test_the_commit_is_dirty_for_a_changed_source_file_not_for_a_written_report(tmp_path):
    git = ["git", "-C", str(tmp_path), "-c", "user.email=t@t", "-c", "user.name=t"]
    for d in ("tba", "reports/paper"):
        (tmp_path / d).mkdir(parents=True)
        (tmp_path / d / "a.txt").write_text("one\n")
    subprocess.run([*git, "init", "-q"], check=True)
    subprocess.run([*git, "add", "."], check=True)
    subprocess.run([*git, "commit", "-qm", "init"], check=True)
    head = subprocess.run([*git, "rev-parse", "HEAD"], capture_output=True, text=True, check=True).stdout.strip()
    assert tracking.git_commit(tmp_path / "tba") == head
    (tmp_path / "reports/paper/a.txt").write_text("rebuilt\n")  # what `make reproduce` ends with
    assert tracking.git_commit(tmp_path / "tba") == head
    (tmp_path / "tba/a.txt").write_text("edited\n")
    assert tracking.git_commit(tmp_path / "tba") == head + "-dirty"


def test_a_cache_hit_is_still_one_run_tagged_as_such(finished, make_cfg):
    cfg, result, client, _ = finished
    again = pipeline.run("babble", make_cfg("tool=T"), quiet=True)
    run = client.get_run(again.run_id)
    assert again.run_id != result.run_id
    assert run.data.tags["tba.cache_hit"] == "true" and run.info.status == "FINISHED"
    assert run.data.metrics["babble.contact_fraction"] == pytest.approx(
        client.get_run(result.run_id).data.metrics["babble.contact_fraction"])


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _tba(tmp_path: Path, uri: str, *args: str, **kw) -> subprocess.Popen:
    env = {**os.environ, "MLFLOW_TRACKING_URI": uri}
    return subprocess.Popen([str(Path(sys.executable).parent / "tba"), *args, "scale=tiny", "babble.workers=1",
                             f"paths.cache={tmp_path / 'cache'}", f"hydra.run.dir={tmp_path / 'outputs'}"],
                            cwd=tmp_path, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            stdin=subprocess.DEVNULL, **kw)


def test_an_unreachable_tracking_server_fails_within_seconds_naming_it(tmp_path):
    uri = f"http://127.0.0.1:{_free_port()}"
    start = time.perf_counter()
    proc = _tba(tmp_path, uri, "stage=babble")
    _, err = proc.communicate(timeout=120)
    seconds = time.perf_counter() - start
    assert proc.returncode == 2 and uri in err and "does not answer" in err and "Traceback" not in err
    assert seconds < 30, f"took {seconds:.0f} s"
    assert not (tmp_path / "cache").exists()


@pytest.mark.slow  # 11-26 s: kept out of the default suite's 5 minutes
def test_several_processes_on_one_fresh_sqlite_store_all_keep_their_runs(tmp_path):
    uri = f"sqlite:///{tmp_path / 'fresh.db'}"
    procs = [_tba(tmp_path, uri, "stage=babble", f"tool={t}") for t in ("bare", "I", "T")]
    outs = [p.communicate(timeout=600) for p in procs]
    for p, (_, err) in zip(procs, outs):
        assert p.returncode == 0, err
    client = mlflow.MlflowClient(tracking_uri=uri)
    runs = client.search_runs([client.get_experiment_by_name("tba").experiment_id])
    assert sorted(r.data.tags["tba.tool"] for r in runs) == ["I", "T", "bare"]
    assert all(r.info.status == "FINISHED" and "babble.contact_fraction" in r.data.metrics for r in runs)


def test_a_termination_wrapped_by_mlflow_still_counts_as_a_termination():
    from mlflow.exceptions import MlflowException

    from tba.tracking import Terminated, terminated

    try:
        try:
            raise Terminated("terminated by signal 15")
        except Exception as inner:  # what MLflow's SQL store does with any error inside a session
            raise MlflowException(str(inner))
    except MlflowException as wrapped:
        assert terminated(wrapped)
    assert not terminated(MlflowException("database is locked")) and not terminated(None)


def test_a_termination_inside_a_foreign_call_still_counts_as_a_termination():
    import ctypes
    import ctypes.util

    from tba.tracking import Terminated, terminated

    class Stopped:  # the signal handler raising while ctypes converts an argument
        @property
        def _as_parameter_(self):
            raise Terminated("terminated by signal 15")

    libc = ctypes.CDLL(ctypes.util.find_library("c"))
    with pytest.raises(ctypes.ArgumentError) as caught:
        libc.abs(Stopped())
    assert terminated(caught.value)
    assert not terminated(ctypes.ArgumentError("argument 1: TypeError: wrong type"))


def test_the_experiment_is_of_the_model_development_kind_so_the_ui_opens_on_its_runs(finished):
    cfg, _, client, _ = finished
    assert client.get_experiment_by_name(cfg.tracking.experiment).tags["mlflow.experimentKind"] == \
        "custom_model_development"


def test_a_store_made_before_the_kind_was_set_gets_it_on_first_use_and_keeps_a_users_note(make_cfg, tmp_path):
    uri = f"sqlite:///{tmp_path / 'old.db'}"
    cfg = make_cfg(f"tracking.uri={uri}")
    client = mlflow.MlflowClient(uri)
    exp = client.create_experiment(cfg.tracking.experiment, tags={"mlflow.note.content": "my own note"})
    assert tracking.experiment_id(client, cfg.tracking) == exp
    tags = client.get_experiment(exp).tags
    assert tags["mlflow.experimentKind"] == "custom_model_development" and tags["mlflow.note.content"] == "my own note"


def _newer_schema(db: Path) -> None:
    import sqlite3

    mlflow.MlflowClient(f"sqlite:///{db}").search_experiments()  # a real store ...
    with sqlite3.connect(db) as con:  # ... as a later MLflow would have migrated it
        con.execute("update alembic_version set version_num = 'ffffffffffff'")


@pytest.mark.parametrize("kind", ["text", "newer"])
def test_a_store_that_cannot_be_read_is_named_in_one_line_with_its_fix_and_left_as_it_was(tmp_path, kind):
    db = tmp_path / "store.db"
    if kind == "text":
        db.write_text("notes, not a database\n")
    else:
        _newer_schema(db)
    before = db.read_bytes()
    proc = _tba(tmp_path, f"sqlite:///{db}", "stage=babble")
    _, err = proc.communicate(timeout=120)
    lines = err.strip().splitlines()
    assert proc.returncode == 2 and "Traceback" not in err and len(lines) == 1, err
    want = {"text": ("not an SQLite database", "move this file away"),
            "newer": ("newer MLflow", "ffffffffffff", "pip install -U mlflow")}[kind]
    assert all(w in lines[0] for w in want) and str(db) in lines[0]
    assert db.read_bytes() == before and not (tmp_path / "cache").exists()


def test_a_store_locked_past_the_retries_is_named_as_locked(tmp_path):
    import sqlite3

    uri = f"sqlite:///{tmp_path / 'locked.db'}"
    client = tracking._client(uri)
    holder = sqlite3.connect(tmp_path / "locked.db", isolation_level=None)
    holder.execute("begin exclusive")  # a writer that never commits (a hung process)
    try:
        with pytest.raises(tracking.StoreError, match="stayed locked through 2 tries"):
            tracking._retry(client.create_experiment, "held", attempts=2)
    finally:
        holder.execute("rollback")
        holder.close()


def test_a_logged_body_model_loads_back_without_mlflows_pickle_warning(make_cfg, caplog):
    import logging

    import torch

    from tba.model import cells
    from tba.model.mtrnn import Sizes

    cfg = make_cfg()
    model = cells.build(Sizes.from_config(cfg), torch.Generator().manual_seed(0))
    with caplog.at_level(logging.WARNING), tracking.stage_run(cfg, "body", "k") as sr:
        tracking.log_torch_model(sr, model, "body")
    assert not [r for r in caplog.records if r.name.startswith("mlflow.pytorch")]
    assert logging.getLogger("mlflow.pytorch").level == logging.NOTSET  # as it was before
    mlflow.set_tracking_uri(cfg.tracking.uri)
    try:
        back = mlflow.pytorch.load_model(f"runs:/{sr.run_id}/body")
    finally:
        mlflow.set_tracking_uri(None)
    assert all(torch.equal(a, b) for a, b in zip(model.state_dict().values(), back.state_dict().values()))
