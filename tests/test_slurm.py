"""Sweeps through a real SLURM scheduler: a one-node cluster on this machine
(tba/slurm_local.py), `hydra/launcher=slurm`, one MLflow server on loopback and one shared
cache. Needs root and `apt-get install -y slurm-wlm munge` (`make test-slurm` installs them)."""

from __future__ import annotations

import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import mlflow
import pandas as pd
import pytest

from tba import reproduce, server, slurm_local

pytestmark = pytest.mark.slurm


@pytest.fixture(scope="module")
def cluster(tmp_path_factory):
    root = tmp_path_factory.mktemp("slurm")
    slurm_local.start(root)  # raises, naming the packages, where SLURM is missing: never skipped
    yield root
    slurm_local.stop(root)


@pytest.fixture(scope="module")
def mlflow_uri(tmp_path_factory):
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    root = tmp_path_factory.mktemp("server")
    proc = subprocess.Popen(server.command(root / "store", "127.0.0.1", port), cwd=root, stdin=subprocess.DEVNULL,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    uri = f"http://127.0.0.1:{port}"
    server.wait_until_up(uri)
    yield uri
    proc.terminate()
    proc.wait(timeout=30)


def sweep_cmd(tmp: Path, *args: str) -> list[str]:
    return [sys.executable, "-m", "tba.cli", "-m", "stage=babble", "scale=tiny", "babble.workers=1", *args,
            "hydra/launcher=slurm", f"hydra.launcher.partition={slurm_local.PARTITION}", "hydra.launcher.timeout_min=10",
            "hydra.launcher.cpus_per_task=1", "hydra.launcher.mem_gb=2", f"hydra.sweep.dir={tmp / 'multirun'}"]


def env_of(cluster: Path, uri: str, tmp: Path) -> dict:
    return {**slurm_local.env(cluster), "MLFLOW_TRACKING_URI": uri, "TBA_CACHE_DIR": str(tmp / "cache")}


def babble_runs(uri: str, tools: set) -> list:
    client = mlflow.MlflowClient(uri)
    exp = client.get_experiment_by_name("tba")
    return [r for r in client.search_runs([exp.experiment_id], max_results=1000)
            if r.data.tags.get("tba.stage") == "babble" and r.data.tags.get("tba.tool") in tools
            and "tba.multirun" not in r.data.tags]


def finished_jobs(cluster: Path, before: set, n: int, wait_s: float = 30.0) -> dict:
    """The jobs finished since `before`, once n of them are: slurmctld writes a job's completion
    record just after the job ends, which can be after the sweep has read the job's result."""
    deadline = time.monotonic() + wait_s
    while True:
        jobs = {j: s for j, s in slurm_local.job_states(cluster).items() if j not in before}
        if len(jobs) >= n or time.monotonic() > deadline:
            return jobs
        time.sleep(0.5)


def test_the_cluster_script_refuses_clearly_where_slurm_is_missing(monkeypatch):
    monkeypatch.setattr(slurm_local.shutil, "which", lambda *a, **k: None)
    with pytest.raises(slurm_local.ClusterError, match="apt-get install -y slurm-wlm munge"):
        slurm_local.check_installed()


def test_a_three_job_sweep_runs_through_slurm_into_one_server_and_one_cache(cluster, mlflow_uri, tmp_path):
    before = set(slurm_local.job_states(cluster))
    out = subprocess.run(sweep_cmd(tmp_path, "tool=bare,I,T"), cwd=tmp_path, env=env_of(cluster, mlflow_uri, tmp_path),
                         capture_output=True, text=True, stdin=subprocess.DEVNULL, timeout=600)
    assert out.returncode == 0, out.stdout[-2000:] + out.stderr[-3000:]
    jobs = finished_jobs(cluster, before, 3)
    assert len(jobs) == 3 and set(jobs.values()) == {"COMPLETED"}, jobs  # SLURM ran each job, none lost
    runs = babble_runs(mlflow_uri, {"bare", "I", "T"})
    assert sorted(r.data.tags["tba.tool"] for r in runs) == ["I", "T", "bare"]
    assert all(r.info.status == "FINISHED" for r in runs)
    parents = {r.data.tags["mlflow.parentRunId"] for r in runs}
    assert len(parents) == 1 and mlflow.MlflowClient(mlflow_uri).get_run(parents.pop()).info.status == "FINISHED"
    assert len(list((tmp_path / "cache" / "babble").iterdir())) == 3  # each entry computed once


def test_a_job_cancelled_mid_run_is_closed_and_resubmitting_finishes_it_reusing_the_rest(cluster, mlflow_uri,
                                                                                         tmp_path):
    env = env_of(cluster, mlflow_uri, tmp_path)
    args = ("tool=L,J", "babble.sequences_per_pose=150")  # long enough (about 30 s) to be cancelled while it babbles
    proc = subprocess.Popen(sweep_cmd(tmp_path, *args), cwd=tmp_path, env=env, stdin=subprocess.DEVNULL,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline, running, babbling = time.monotonic() + 240, [], []
    while time.monotonic() < deadline and (len(running) < 2 or len(babbling) < 2):
        q = subprocess.run(["squeue", "-h", "-t", "R", "-o", "%i"], env=env, capture_output=True, text=True)
        running = q.stdout.split()
        babbling = [r for r in babble_runs(mlflow_uri, {"L", "J"}) if r.info.status == "RUNNING"]
        time.sleep(0.5)
    assert len(running) == 2 and len(babbling) == 2, "the two jobs never babbled together"
    subprocess.run(["scancel", running[0]], env=env, check=True)  # mid-babbling: its MLflow run is open
    assert proc.wait(timeout=600) != 0, slurm_local.job_states(cluster)  # the sweep reports the lost job
    first = babble_runs(mlflow_uri, {"L", "J"})
    assert first and all(r.info.status in ("FINISHED", "KILLED") for r in first), [r.info.status for r in first]
    assert any(r.info.status == "KILLED" for r in first)  # the cancelled one, closed as it died
    again = subprocess.run(sweep_cmd(tmp_path, *args), cwd=tmp_path, env=env, capture_output=True, text=True,
                           stdin=subprocess.DEVNULL, timeout=600)
    assert again.returncode == 0, again.stderr[-3000:]
    second = [r for r in babble_runs(mlflow_uri, {"L", "J"}) if r.info.run_id not in {f.info.run_id for f in first}]
    assert sorted(r.data.tags["tba.tool"] for r in second) == ["J", "L"]
    assert all(r.info.status == "FINISHED" for r in second)
    hits = {r.data.tags["tba.tool"]: r.data.tags["tba.cache_hit"] for r in second}
    finished_first = {r.data.tags["tba.tool"] for r in first if r.info.status == "FINISHED"}
    assert all(hits[t] == "true" for t in finished_first) and "false" in hits.values()  # the rest reused
    assert len(list((tmp_path / "cache" / "babble").iterdir())) == 2
    assert os.path.exists(cluster / "jobcomp.log")


def test_the_tiny_reproduction_through_slurm_builds_the_report_a_local_run_of_the_seed_builds(cluster, mlflow_uri,
                                                                                             tmp_path):
    # every job computes on the config's one thread, so where it runs cannot move a number
    common = [sys.executable, "-m", "tba.reproduce", "--seeds", "1"]
    tiny = ["scale=tiny", "babble.workers=1", f"report.root={tmp_path / 'reports'}"]
    before = set(slurm_local.job_states(cluster))
    slurm = subprocess.run(
        [*common, "--name", "slurm", "--launcher", "slurm", *tiny, f"hydra.launcher.partition={slurm_local.PARTITION}",
         "hydra.launcher.timeout_min=20", "hydra.launcher.cpus_per_task=1", "hydra.launcher.mem_gb=2",
         f"hydra.sweep.dir={tmp_path / 'multirun'}"],
        cwd=tmp_path, env=env_of(cluster, mlflow_uri, tmp_path), capture_output=True, text=True,
        stdin=subprocess.DEVNULL, timeout=1500)
    assert slurm.returncode == 0, slurm.stdout[-3000:] + slurm.stderr[-3000:]
    assert "through SLURM" in slurm.stdout
    n = len(reproduce.FIRST) + len(reproduce.QUEUE)  # one SLURM job per experiment and extractor
    jobs = finished_jobs(cluster, before, n)
    # at least n: an earlier test's job whose completion record came late may be among them
    assert len(jobs) >= n and set(jobs.values()) == {"COMPLETED"}, jobs
    local_env = {**os.environ, "MLFLOW_TRACKING_URI": f"sqlite:///{tmp_path / 'local.db'}",
                 "TBA_CACHE_DIR": str(tmp_path / "local_cache")}
    local = subprocess.run([*common, "--name", "local", "--workers", "2", *tiny,
                            f"hydra.sweep.dir={tmp_path / 'local_multirun'}"],
                           cwd=tmp_path, env=local_env, capture_output=True, text=True, stdin=subprocess.DEVNULL,
                           timeout=1500)
    assert local.returncode == 0, local.stdout[-3000:] + local.stderr[-3000:]
    cols = ["figure", "quantity", "features", "seed", "value"]
    numbers = {name: pd.read_csv(tmp_path / "reports" / name / "numbers.csv")[cols].sort_values(cols[:4])
               .reset_index(drop=True) for name in ("slurm", "local")}
    assert len(numbers["slurm"]) > 100
    pd.testing.assert_frame_equal(numbers["slurm"], numbers["local"], check_exact=True)


def test_a_sigterm_to_the_reproduction_through_slurm_cancels_its_jobs_and_leaves_no_run_running(cluster, mlflow_uri,
                                                                                                tmp_path):
    env = env_of(cluster, mlflow_uri, tmp_path)
    proc = subprocess.Popen(
        [sys.executable, "-m", "tba.reproduce", "--seeds", "3", "--no-report", "--launcher", "slurm", "scale=tiny",
         "babble.workers=1", f"hydra.launcher.partition={slurm_local.PARTITION}", "hydra.launcher.timeout_min=10",
         "hydra.launcher.cpus_per_task=1", "hydra.launcher.mem_gb=2", f"hydra.sweep.dir={tmp_path / 'multirun'}"],
        cwd=tmp_path, env=env, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    name = f"tba-reproduce-{proc.pid}"
    client = mlflow.MlflowClient(mlflow_uri)

    def ours(status: str = "") -> list:
        exp = client.get_experiment_by_name("tba")
        query = "tags.`tba.seed` = '3'" + (f" and attributes.status = '{status}'" if status else "")
        return client.search_runs([exp.experiment_id], query) if exp else []

    def queued() -> list[str]:
        q = subprocess.run(["squeue", "-h", "-n", name, "-o", "%i"], env=env, capture_output=True, text=True)
        return q.stdout.split()

    deadline = time.monotonic() + 240
    while time.monotonic() < deadline and not (queued() and ours("RUNNING")):
        time.sleep(0.5)
    assert queued() and ours("RUNNING"), "the first job never ran on the cluster"
    proc.send_signal(signal.SIGTERM)
    out, err = proc.communicate(timeout=300)
    assert proc.returncode == 143, err[-3000:]
    assert "Traceback" not in err and "stopped by SIGTERM" in err.strip().splitlines()[-1]
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and (queued() or ours("RUNNING")):  # scancel's SIGTERM closes them KILLED
        time.sleep(0.5)
    assert not queued(), "a job of the stopped reproduction is still queued or running"
    assert ours() and not ours("RUNNING") and any(r.info.status == "KILLED" for r in ours())
