"""The `tba` command end to end, as a user runs it (a subprocess, no standard input)."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import mlflow
import pytest

TBA = str(Path(sys.executable).parent / "tba")


def run_tba(tmp_path: Path, *args: str) -> subprocess.CompletedProcess:
    env = {**os.environ, "MLFLOW_TRACKING_URI": f"sqlite:///{tmp_path / 'mlflow.db'}"}
    return subprocess.run([TBA, *args, "scale=tiny", "babble.workers=1", f"paths.cache={tmp_path / 'cache'}",
                           f"hydra.run.dir={tmp_path / 'outputs'}",
                           f"hydra.sweep.dir={tmp_path / 'multirun'}"],
                          cwd=tmp_path, env=env, capture_output=True, text=True, stdin=subprocess.DEVNULL,
                          timeout=300)


def test_a_multirun_over_tools_nests_one_run_per_tool_under_a_parent(tmp_path):
    out = run_tba(tmp_path, "-m", "stage=babble", "tool=bare,I")
    assert out.returncode == 0, out.stderr
    # every stage says where its results are
    assert out.stdout.count("data set   ") == 2 and out.stdout.count("recording  ") == 2
    assert "MLflow     run " in out.stdout
    client = mlflow.MlflowClient(tracking_uri=f"sqlite:///{tmp_path / 'mlflow.db'}")
    runs = client.search_runs([client.get_experiment_by_name("tba").experiment_id])
    parents = [r for r in runs if r.data.tags.get("tba.multirun") == "parent"]
    assert len(parents) == 1 and parents[0].info.status == "FINISHED"
    children = [r for r in runs if r.data.tags.get("mlflow.parentRunId") == parents[0].info.run_id]
    assert sorted(r.data.tags["tba.tool"] for r in children) == ["I", "bare"]
    assert all(r.info.status == "FINISHED" for r in children)
    assert len(list((tmp_path / "cache" / "babble").iterdir())) == 2


def test_unknown_tool_on_the_command_line_lists_the_known_ones(tmp_path):
    out = run_tba(tmp_path, "tool=spoon")
    assert out.returncode != 0
    for known in ("bare", "I", "T", "L", "J", "Y", "C"):
        assert f"\t{known}\n" in out.stderr
    assert "Traceback" not in out.stderr


def test_a_bad_tool_value_exits_with_a_message_not_a_traceback(tmp_path):
    out = run_tba(tmp_path, "tool=T", "tool.segments.0.width=0")
    assert out.returncode == 2
    assert "tool.segments[0].width must be > 0, got 0" in out.stderr
    assert "Traceback" not in out.stderr


def test_a_failing_multirun_marks_its_parent_run_failed(tmp_path):
    out = run_tba(tmp_path, "-m", "tool=bare,T", "babble.control_period_s=0.003")
    assert out.returncode == 2 and "babble.control_period_s" in out.stderr
    client = mlflow.MlflowClient(tracking_uri=f"sqlite:///{tmp_path / 'mlflow.db'}")
    runs = client.search_runs([client.get_experiment_by_name("tba").experiment_id])
    parents = [r for r in runs if r.data.tags.get("tba.multirun") == "parent"]
    assert len(parents) == 1 and parents[0].info.status == "FAILED"


@pytest.mark.slow
def test_the_all_tools_sweep_definition_babbles_every_shipped_tool(tmp_path):
    sweeps = Path(__file__).resolve().parent.parent / "sweeps"
    out = run_tba(tmp_path, "-m", "--config-dir", str(sweeps), "--config-name", "babble_all_tools")
    assert out.returncode == 0, out.stderr
    client = mlflow.MlflowClient(tracking_uri=f"sqlite:///{tmp_path / 'mlflow.db'}")
    runs = client.search_runs([client.get_experiment_by_name("tba").experiment_id])
    tools = sorted(r.data.tags["tba.tool"] for r in runs if "tba.tool" in r.data.tags)
    assert tools == sorted(["bare", "I", "T", "L", "J", "Y", "C"])
    # the command line's scale=tiny wins over the sweep's scale=paper
    assert all(r.data.params.get("babble.sequences_per_pose") == "2" for r in runs if "tba.tool" in r.data.tags)


@pytest.mark.slow
def test_the_pb_selection_sweep_runs_the_tools_stage_once_per_condition(tmp_path):
    sweeps = Path(__file__).resolve().parent.parent / "sweeps"
    out = run_tba(tmp_path, "-m", "--config-dir", str(sweeps), "--config-name", "pb_all_vs_contact",
                  "mtrnn.recognize_tools=[L]", "features.eval_tools=[L]", "babble.sequences_per_pose=6",
                  "split.heldout_fraction=0.3")
    assert out.returncode == 0, out.stderr
    client = mlflow.MlflowClient(tracking_uri=f"sqlite:///{tmp_path / 'mlflow.db'}")
    runs = client.search_runs([client.get_experiment_by_name("tba").experiment_id])
    tools_runs = [r for r in runs if r.data.tags.get("tba.stage") == "tools" and "tba.multirun" not in r.data.tags]
    assert sorted(r.data.params["babble.select"] for r in tools_runs) == ["all", "contact"]
    assert all(r.info.status == "FINISHED" and "pb.silhouette" in r.data.metrics for r in tools_runs)
    # both conditions bend one body (mtrnn.body_select=all): it is trained once
    bodies = [r for r in runs if r.data.tags.get("tba.stage") == "body" and r.data.tags.get("tba.cache_hit") == "false"]
    assert len(bodies) == 1
