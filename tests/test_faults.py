"""Bad input fails early and clearly; interrupted or corrupt files never pass for data."""

from __future__ import annotations

import multiprocessing as mp
import os
import signal
import time
from pathlib import Path

import mlflow
import numpy as np
import pytest
from hydra.errors import ConfigCompositionException, MissingConfigException

from tba import artifacts, cache, pipeline
from tba.artifacts import ArtifactError
from tba.config import ConfigError
from tba.sim import dataset
from tba.stages import babble as stage


def _runs(uri: str) -> int:
    client = mlflow.MlflowClient(tracking_uri=uri)
    exp = client.get_experiment_by_name("tba")
    return 0 if exp is None else len(client.search_runs([exp.experiment_id], max_results=10000))


def test_unknown_tool_names_the_known_ones(make_cfg):
    with pytest.raises(MissingConfigException) as err:
        make_cfg("tool=spoon")
    message = str(err.value)
    assert "tool/spoon" in message
    for known in ("bare", "I", "T", "L", "J", "Y", "C"):
        assert f"\t{known}\n" in message + "\n"


def test_a_misspelt_config_key_is_an_error_naming_it(make_cfg):
    with pytest.raises(ConfigCompositionException) as err:
        make_cfg("babble.sequences_per_pse=3")
    assert "sequences_per_pse" in str(err.value) + str(err.value.__cause__)


def test_a_misspelt_key_in_a_user_tool_file_is_an_error_naming_it(make_cfg, tmp_path):
    (tmp_path / "tool").mkdir()
    (tmp_path / "tool" / "spork.yaml").write_text(
        "name: spork\nsegments:\n  - {lenght: 0.2, width: 0.02}\n")
    with pytest.raises(ConfigCompositionException) as err:
        make_cfg("tool=spork", f"hydra.searchpath=[file://{tmp_path}]")
    assert "lenght" in str(err.value) + str(err.value.__cause__)


def test_a_user_tool_from_an_own_config_dir_needs_no_code(make_cfg, tmp_path):
    (tmp_path / "tool").mkdir()
    (tmp_path / "tool" / "rake.yaml").write_text(
        "name: rake\nsegments:\n"
        "  - {length: 0.18, width: 0.02}\n"
        "  - {length: 0.16, width: 0.02, x: 0.18, y: -0.08, angle: 90}\n"
        "  - {length: 0.04, width: 0.02, x: 0.18, y: 0.08, angle: 180}\n")
    cfg = make_cfg("tool=rake", f"hydra.searchpath=[file://{tmp_path}]")
    result = pipeline.run("babble", cfg, quiet=True)
    assert result.meta["tool"] == "rake" and result.arrays["images"].shape[0] == 4


@pytest.mark.parametrize("key,value", [("length", 0.0), ("width", -0.02)])
def test_a_non_positive_segment_size_fails_before_any_simulation(make_cfg, key, value):
    cfg = make_cfg("tool=T", f"tool.segments.1.{key}={value}")
    before = _runs(cfg.tracking.uri)
    with pytest.raises(ConfigError, match=rf"tool\.segments\[1\]\.{key}"):
        pipeline.run("babble", cfg, quiet=True)
    assert _runs(cfg.tracking.uri) == before  # nothing was started
    assert not Path(cfg.paths.cache).exists()


def test_bad_babble_timing_names_the_key(make_cfg):
    with pytest.raises(ConfigError, match="babble.control_period_s"):
        pipeline.run("babble", make_cfg("babble.control_period_s=0.003"), quiet=True)


def _write_slowly(path: str) -> None:
    def write(f):
        f.write(b"PK" + b"\0" * 1024)
        f.flush()
        time.sleep(60)

    artifacts.atomic_write(path, write)


def test_a_killed_writer_leaves_nothing_that_passes_for_a_data_set(make_cfg):
    cfg = make_cfg("tool=I")
    entry = cache.entry(cfg.paths.cache, stage.STAGE, pipeline.key("babble", cfg))
    target = entry / "dataset.npz"
    child = mp.get_context("spawn").Process(target=_write_slowly, args=(str(target),))
    child.start()
    deadline = time.time() + 30
    while not list(entry.glob(".*.tmp")) and time.time() < deadline:
        time.sleep(0.05)
    os.kill(child.pid, signal.SIGKILL)
    child.join()
    assert list(entry.glob(".*.tmp")), "the writer should have died mid-write"
    assert not target.exists()
    result = pipeline.run("babble", cfg, quiet=True)  # no complete entry: simulate afresh
    assert not result.cache_hit and target.exists()
    assert not list(entry.glob(".*.tmp")), "stale temporaries are cleared"
    dataset.load(target)


def test_a_corrupt_data_set_is_a_clear_error_and_its_run_is_marked_failed(make_cfg):
    cfg = make_cfg("tool=bare")
    result = pipeline.run("babble", cfg, quiet=True)
    data = result.path.read_bytes()
    result.path.write_bytes(data[: len(data) // 2])  # truncated, as by a full disk
    with pytest.raises(ArtifactError, match="corrupt or truncated") as err:
        dataset.load(result.path)
    assert str(result.path) in str(err.value)
    with pytest.raises(ArtifactError):
        pipeline.run("babble", cfg, quiet=True)
    client = mlflow.MlflowClient(tracking_uri=cfg.tracking.uri)
    exp = client.get_experiment_by_name("tba")
    last = client.search_runs([exp.experiment_id], order_by=["attributes.start_time DESC"], max_results=1)[0]
    assert last.info.status == "FAILED" and "corrupt" in last.data.tags["tba.error"]


def test_a_data_set_with_a_wrong_array_is_refused(make_cfg, tmp_path):
    result = pipeline.run("babble", make_cfg("tool=bare"), quiet=True)
    arrays, meta = dataset.load(result.path)
    arrays["images"] = arrays["images"].astype(np.float32)
    artifacts.save_arrays(tmp_path / "bad.npz", arrays, meta)
    with pytest.raises(ArtifactError, match="images is float32"):
        dataset.load(tmp_path / "bad.npz")
    not_a_dataset = tmp_path / "other.npz"
    artifacts.save_arrays(not_a_dataset, {"x": np.zeros(3)}, {"format": "something.else"})
    with pytest.raises(ArtifactError, match="not a babbling data set"):
        dataset.load(not_a_dataset)


def test_a_user_tool_without_segments_is_an_error_naming_the_field(make_cfg, tmp_path):
    (tmp_path / "tool").mkdir()
    (tmp_path / "tool" / "stub.yaml").write_text("name: stub\n")
    cfg = make_cfg("tool=stub", f"hydra.searchpath=[file://{tmp_path}]")
    with pytest.raises(ConfigError, match="no `segments`.*segments: \\[\\]"):
        pipeline.run("babble", cfg, quiet=True)


def test_an_autoencoder_without_hidden_layers_is_refused_naming_the_key(make_cfg):

    with pytest.raises(ConfigError, match=r"features\.hidden=\[\]"):
        pipeline.run("features", make_cfg("features=dnn", "features.hidden=[]"), quiet=True)


def _open_a_run_and_die(cfg) -> None:
    from tba.stages import entry

    with entry.opened(cfg, stage.STAGE, pipeline.key("babble", cfg), "dataset.npz"):
        os.kill(os.getpid(), signal.SIGKILL)


def test_a_run_whose_process_was_killed_is_marked_killed_when_its_stage_next_runs(make_cfg):
    cfg = make_cfg()
    child = mp.get_context("spawn").Process(target=_open_a_run_and_die, args=(cfg,))
    child.start()
    child.join(120)
    assert child.exitcode == -signal.SIGKILL
    client = mlflow.MlflowClient(tracking_uri=cfg.tracking.uri)
    exp = client.get_experiment_by_name("tba").experiment_id
    ghost = [r for r in client.search_runs([exp], "attributes.status = 'RUNNING'")
             if r.data.tags.get("tba.cache_key") == pipeline.key("babble", cfg)]
    assert len(ghost) == 1
    pipeline.run("babble", cfg, quiet=True)
    after = client.get_run(ghost[0].info.run_id)
    assert after.info.status == "KILLED" and "killed" in after.data.tags["tba.error"]
    statuses = {r.info.status for r in client.search_runs([exp]) if r.data.tags.get("tba.cache_key") == pipeline.key("babble", cfg)}
    assert statuses == {"KILLED", "FINISHED"}


def _alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return False
    return state not in ("Z", "X")  # a zombie has ended; only its parent's reaping is left


def _pool_then_die(pid_file: str) -> None:
    from tba.sim.pool import make_pool

    pool = make_pool(2)
    pids = {pool.submit(os.getpid).result() for _ in range(8)}
    Path(pid_file).write_text(" ".join(map(str, pids)))
    os.kill(os.getpid(), signal.SIGKILL)


def test_simulator_workers_end_when_their_parent_is_killed(tmp_path):
    pid_file = tmp_path / "workers"
    child = mp.get_context("spawn").Process(target=_pool_then_die, args=(str(pid_file),))
    child.start()
    child.join(120)
    assert child.exitcode == -signal.SIGKILL
    workers = [int(p) for p in pid_file.read_text().split()]
    assert workers and all(w != child.pid for w in workers)
    deadline = time.monotonic() + 15
    while any(map(_alive, workers)) and time.monotonic() < deadline:
        time.sleep(0.2)
    assert not any(map(_alive, workers)), "orphaned babbling workers outlived their parent"
