"""Sweeps past one process: joblib's parallel jobs on one SQLite store, submitit's local
executor, a SLURM launcher config, an MLflow server on loopback, and two processes that
compute the same cache entry at once. Each runs the real `tba` command."""

from __future__ import annotations

import json
import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import mlflow
import pytest

from tba import server, tracking

TOOLS = ("bare", "I", "T", "L")


def tba_cmd(tmp: Path, *args: str) -> list[str]:
    return [sys.executable, "-m", "tba.cli", *args, "scale=tiny", f"paths.cache={tmp / 'cache'}",
            f"hydra.run.dir={tmp / 'outputs'}", f"hydra.sweep.dir={tmp / 'multirun'}"]


def tba(tmp: Path, uri: str, *args: str, timeout: int = 600) -> subprocess.CompletedProcess:
    return subprocess.run(tba_cmd(tmp, *args), cwd=tmp, env={**os.environ, "MLFLOW_TRACKING_URI": uri},
                          capture_output=True, text=True, stdin=subprocess.DEVNULL, timeout=timeout)


def stage_runs(uri: str, stage: str) -> list:
    client = mlflow.MlflowClient(uri)
    exp = client.get_experiment_by_name("tba")
    return [r for r in client.search_runs([exp.experiment_id]) if r.data.tags.get("tba.stage") == stage
            and "tba.multirun" not in r.data.tags]


def assert_runs_hold_their_entries_metrics(tmp: Path, uri: str, runs: list) -> None:
    """Every metric a stage stored in its cache entry reached its MLflow run (its table)."""
    for r in runs:
        stored = json.loads((tmp / "cache" / "babble" / r.data.tags["tba.cache_key"] / "metrics.json").read_text())
        logged = tracking.run_metrics(mlflow.MlflowClient(uri), r.info.run_id)
        assert stored and {k: v for k, v in logged.items() if not k.startswith("run.")} == stored


@pytest.mark.slow
def test_joblib_runs_four_babbling_jobs_two_at_a_time_on_a_fresh_sqlite_store(tmp_path):
    uri = f"sqlite:///{tmp_path / 'mlflow.db'}"  # does not exist yet: the sweep creates it before any job
    out = tba(tmp_path, uri, "-m", "stage=babble", f"tool={','.join(TOOLS)}", "hydra/launcher=joblib",
              "hydra.launcher.n_jobs=2")  # babble.workers stays 0: a process pool per job, nested in loky
    assert out.returncode == 0, out.stderr[-3000:]
    assert "simulating in this process instead of" in out.stdout  # the nested-pool choice, said
    runs = stage_runs(uri, "babble")
    assert sorted(r.data.tags["tba.tool"] for r in runs) == sorted(TOOLS)
    assert all(r.info.status == "FINISHED" for r in runs)
    assert_runs_hold_their_entries_metrics(tmp_path, uri, runs)
    assert all(r.data.metrics["babble.workers"] == 1 for r in runs)
    parent = mlflow.MlflowClient(uri).get_run(runs[0].data.tags["mlflow.parentRunId"])
    assert parent.info.status == "FINISHED" and {r.data.tags["mlflow.parentRunId"] for r in runs} == {parent.info.run_id}


@pytest.mark.slow
def test_submitit_local_executor_runs_a_sweep(tmp_path):
    uri = f"sqlite:///{tmp_path / 'mlflow.db'}"
    out = tba(tmp_path, uri, "-m", "stage=babble", "tool=bare,I", "babble.workers=1", "hydra/launcher=submitit_local",
              "hydra.launcher.timeout_min=10")
    assert out.returncode == 0, out.stderr[-3000:]
    runs = stage_runs(uri, "babble")
    assert sorted(r.data.tags["tba.tool"] for r in runs) == ["I", "bare"]
    assert all(r.info.status == "FINISHED" for r in runs)
    assert list((tmp_path / "multirun" / ".submitit").iterdir())  # submitit's job folders: it did launch them


def test_the_slurm_launcher_config_composes_with_its_cluster_settings(tmp_path):
    out = subprocess.run([sys.executable, "-m", "tba.cli", "--cfg", "hydra", "-p", "hydra.launcher",
                          "hydra/launcher=slurm", "hydra.launcher.partition=gpu"], cwd=tmp_path, capture_output=True,
                         text=True, stdin=subprocess.DEVNULL, timeout=120)
    assert out.returncode == 0, out.stderr[-3000:]
    assert "SlurmLauncher" in out.stdout and "partition: gpu" in out.stdout
    assert "timeout_min: 240" in out.stdout and "cpus_per_task: 2" in out.stdout


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.mark.slow
def test_a_sweep_logs_runs_and_artifacts_to_an_mlflow_server_on_loopback(tmp_path):
    port = _free_port()
    proc = subprocess.Popen(server.command(tmp_path / "server", "127.0.0.1", port), cwd=tmp_path,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, stdin=subprocess.DEVNULL)
    uri = f"http://127.0.0.1:{port}"
    try:
        server.wait_until_up(uri)
        out = tba(tmp_path, uri, "-m", "stage=babble", "tool=bare,T", "babble.workers=1")
        assert out.returncode == 0, out.stderr[-3000:]
        runs = stage_runs(uri, "babble")
        assert sorted(r.data.tags["tba.tool"] for r in runs) == ["T", "bare"]
        assert all(r.info.status == "FINISHED" for r in runs)
        assert_runs_hold_their_entries_metrics(tmp_path, uri, runs)
        files = [a.path for a in mlflow.MlflowClient(uri).list_artifacts(runs[0].info.run_id, "figures")]
        assert files and (tmp_path / "server" / "mlartifacts").is_dir()  # the server stored them itself
    finally:
        proc.terminate()
        proc.wait(timeout=30)


@pytest.mark.slow  # 11-26 s: kept out of the default suite's 5 minutes
def test_two_processes_computing_the_same_cache_entry_both_succeed_with_one_entry(tmp_path):
    uri = f"sqlite:///{tmp_path / 'mlflow.db'}"
    env = {**os.environ, "MLFLOW_TRACKING_URI": uri}
    cmds = [tba_cmd(tmp_path, "stage=babble", "tool=T", "babble.workers=1", f"hydra.run.dir={tmp_path / f'out{i}'}")
            for i in range(2)]
    procs = [subprocess.Popen(c, cwd=tmp_path, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                              stdin=subprocess.DEVNULL) for c in cmds]
    outs = [p.communicate(timeout=600) for p in procs]
    assert all(p.returncode == 0 for p in procs), [o[1][-2000:] for o in outs]
    entries = [p for p in (tmp_path / "cache" / "babble").iterdir() if p.is_dir()]
    assert len(entries) == 1 and (entries[0] / "metrics.json").exists()
    assert not [f for f in entries[0].rglob("*") if ".tmp" in f.name]  # no temporaries left behind
    runs = stage_runs(uri, "babble")
    assert len(runs) == 2 and all(r.info.status == "FINISHED" for r in runs)
    assert sorted(r.data.tags["tba.cache_hit"] for r in runs) == ["false", "true"]  # one computed, one reused


@pytest.mark.slow  # 11-26 s: kept out of the default suite's 5 minutes
def test_a_sigterm_stops_a_local_sweep_and_closes_its_runs_killed(tmp_path):
    uri = f"sqlite:///{tmp_path / 'mlflow.db'}"
    client = mlflow.MlflowClient(uri)
    client.search_experiments()  # the schema, before the sweep and this test both write it
    # 150 sequences per pose: the first job is still babbling when the signal comes
    proc = subprocess.Popen(tba_cmd(tmp_path, "-m", "stage=babble", "tool=bare,T", "babble.workers=1",
                                    "babble.sequences_per_pose=150"),
                            cwd=tmp_path, env={**os.environ, "MLFLOW_TRACKING_URI": uri}, stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL, text=True)
    # the first job's cache entry appears once its run is open; watched on disk, not in the SQLite
    # store, which the sweep is writing
    entries, deadline = tmp_path / "cache" / "babble", time.monotonic() + 120
    while time.monotonic() < deadline and proc.poll() is None and not (entries.is_dir() and any(entries.iterdir())):
        time.sleep(0.2)
    time.sleep(2.0)
    assert proc.poll() is None, "the sweep ended before its first job babbled"
    proc.send_signal(signal.SIGTERM)
    out, _ = proc.communicate(timeout=120)
    assert proc.returncode == 143, out[-3000:]
    assert "[sweep] stopped" in out and "job 2/2 started" not in out, out[-3000:]
    runs = client.search_runs([client.get_experiment_by_name("tba").experiment_id])
    assert {r.info.status for r in runs} == {"KILLED"}, [(r.info.run_name, r.info.status) for r in runs]
    assert [r.data.tags["tba.tool"] for r in stage_runs(uri, "babble")] == ["bare"]
