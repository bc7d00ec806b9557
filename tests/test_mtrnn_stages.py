"""The body and tools stages end to end at tiny scale: caching, tracking, frozen body."""

from __future__ import annotations

import mlflow
import numpy as np
import pytest
import torch

from tba.config import ConfigError
from tba.recording import entity_rows
from tba.stages import body as body_stage
from tba.stages import tools as tools_stage


@pytest.fixture(scope="module")
def tools_run(tmp_path_factory, tracking_uri):
    from tests.conftest import compose_config

    tmp = tmp_path_factory.mktemp("mtrnn")
    cfg = compose_config("stage=tools", "scale=tiny", "babble.workers=1", f"paths.cache={tmp / 'cache'}",
                         f"paths.runs={tmp / 'runs'}", f"tracking.uri={tracking_uri}",
                         "mtrnn.recognize_tools=[L,C]", "features.eval_tools=[L,C]")
    return cfg, tools_stage.run(cfg, quiet=True)


def test_tools_stage_runs_everything_upstream_and_logs_the_pb_space(tools_run):
    cfg, result = tools_run
    client = mlflow.MlflowClient(tracking_uri=cfg.tracking.uri)
    run = client.get_run(result.run_id)
    assert run.info.status == "FINISHED"
    m = run.data.metrics
    assert -1.0 <= m["pb.silhouette"] <= 1.0
    for t in ("bare", "I", "T", "L", "C"):
        assert f"pb.variance.{t}" in m
    assert result.pb.shape == (4 * 5, cfg.mtrnn.pb)  # 4 sequences per tool, 3 trained + 2 recognised
    assert list(result.recognised) == [False] * 12 + [True] * 8
    figures = {a.path for a in client.list_artifacts(result.run_id, "figures")}
    assert "figures/pb_pca.png" in figures
    table = client.download_artifacts(result.run_id, "tables/pb_variance.md")
    text = open(table).read()
    assert "| L | recognised | 4 |" in text and "| T | trained | 4 |" in text
    rows = entity_rows(client.download_artifacts(result.run_id, "recordings/tools.rrd"))
    assert rows["/closed_loop/image"] == rows["/actual/image"] > 0
    # body ran nested in the tools run, with its own metrics
    body_runs = client.search_runs([run.info.experiment_id],
                                   filter_string=f"tags.mlflow.parentRunId = '{result.run_id}' and tags.`tba.stage` = 'body'")
    assert len(body_runs) == 1
    bm = body_runs[0].data.metrics
    assert bm["body.heldout_mse.open_loop"] < 0.25 and "body.heldout_mse.closed_loop" in bm


def test_the_tools_phase_leaves_every_body_weight_bit_identical(tools_run, monkeypatch):
    cfg, _ = tools_run
    body = body_stage.run(cfg, quiet=True)
    stored = body.path.read_bytes()
    calls = []
    real_fit = tools_stage.fit.fit

    def spy(model, teacher, cs0, pb, train, *args, **kwargs):  # the real training, with weight snapshots
        before = {k: getattr(model, k).detach().clone() for k in ("W", "b", "V")}
        out = real_fit(model, teacher, cs0, pb, train, *args, **kwargs)
        calls.append({k: torch.equal(v, getattr(model, k)) for k, v in before.items()})
        return out

    monkeypatch.setattr(tools_stage.fit, "fit", spy)
    c = cfg.copy()
    c.mtrnn.pb_epochs = 61  # a new tools entry: PB training runs again (body is a cache hit)
    tools_stage.run(c, quiet=True)
    assert calls and all(call["W"] and call["b"] for call in calls)  # PB training and recognition alike
    assert any(not call["V"] for call in calls)  # ... while the PB weights did learn
    assert body.path.read_bytes() == stored


def test_rerunning_body_and_tools_is_a_cache_hit(tools_run):
    cfg, result = tools_run
    again = tools_stage.run(cfg, quiet=True)
    assert again.cache_hit and again.cache_key == result.cache_key
    assert np.array_equal(again.pb, result.pb)
    assert body_stage.run(cfg, quiet=True).cache_hit


def test_contact_selection_learns_from_touching_sequences_only(make_cfg):
    from tba.stages import babble

    cfg = make_cfg("tool=bare")
    arrays = babble.run(cfg, quiet=True).arrays
    arrays["contact"][0] = False  # a sequence without any touch
    assert 0 not in body_stage.selected(arrays, "contact")
    assert list(body_stage.selected(arrays, "all")) == list(range(len(arrays["contact"])))
    with pytest.raises(ConfigError, match="babble.select"):
        body_stage.validate(make_cfg("babble.select=some"))
    with pytest.raises(ConfigError, match="mtrnn.feedback"):
        body_stage.validate(make_cfg("mtrnn.feedback=1.0"))
