"""Feature extractors: SOM ordering, extractor files, and the features stage end to end."""

from __future__ import annotations

import mlflow
import numpy as np
import pytest
import torch

from tba.artifacts import ArtifactError
from tba.config import ConfigError
from tba.features import extractor as fx
from tba.features import probe, som
from tba.recording import entity_rows
from tba.sim.dataset import split_sequences
from tba.stages import features as stage


def test_the_som_orders_a_toy_data_set():
    # points along a closed-off 2-D square: a trained map should lay its grid over it in order
    gen = torch.Generator().manual_seed(0)
    x = torch.rand(2000, 2, generator=gen)
    w, tau = som.train(x, 6, 6, 40, 0.0, 0.5, gen)
    coords = som.grid(6, 6)
    unit = som.sq_distances(coords, coords)
    ref = som.sq_distances(w, w).sqrt()
    neighbours = ref[unit == 1].mean()  # reference-vector distance of grid neighbours
    others = ref[unit > 4].mean()  # ... of units at least 3 cells apart
    assert neighbours < 0.4 * others
    # topographic error: the second-best unit of almost every point neighbours its best unit
    best2 = som.sq_distances(x, w).topk(2, largest=False).indices
    assert (unit[best2[:, 0], best2[:, 1]] <= 2).float().mean() > 0.9
    # an untrained (random) map is not ordered
    rand = x[torch.randperm(2000, generator=gen)[:36]]
    rref = som.sq_distances(rand, rand).sqrt()
    assert rref[unit == 1].mean() > 0.6 * rref[unit > 4].mean()
    assert tau > 0


def test_the_linear_probe_recovers_a_linear_signal():
    rng = np.random.default_rng(0)
    f = rng.uniform(size=(500, 5))
    px = f[:, :2] * [30, 20] + [1, 2]
    w = probe.fit(f[:400], px[:400], ridge=1e-8)
    assert probe.error_px(w, f[400:], px[400:]) < 0.1
    assert probe.error_px(probe.fit(f[:400], rng.permutation(px[:400])), f[400:], px[400:]) > 3


@pytest.fixture(scope="module")
def trained(tmp_path_factory, tracking_uri):
    """One tiny DNN-HF features run (babbling bare, I, T and the unseen L, J, Y, C)."""
    from tests.conftest import compose_config

    tmp = tmp_path_factory.mktemp("features")
    cfg = compose_config("stage=features", "scale=tiny", "babble.workers=1", f"paths.cache={tmp / 'cache'}",
                         f"paths.runs={tmp / 'runs'}", f"tracking.uri={tracking_uri}")
    return cfg, stage.run(cfg, quiet=True)


def test_extract_save_load_extract_gives_identical_features(trained, tmp_path):
    _, result = trained
    images = result.data["T"].arrays["images"]
    before = fx.extract(result.extractor, images)
    fx.save(tmp_path / "ex.npz", result.extractor)
    again = fx.extract(fx.load(tmp_path / "ex.npz"), images)
    assert before.shape == (*images.shape[:2], 25) and before.dtype == np.float32
    assert np.array_equal(before, again)
    # every feature spans exactly [0.1, 0.9] on the training images (held-out sequences excluded)
    cfg, _ = trained
    train_images = []
    for t in ("bare", "I", "T"):
        imgs = result.data[t].arrays["images"]
        seqs, _ = split_sequences(len(imgs), cfg.features.heldout_fraction, cfg.features.seed)
        train_images.append(imgs[seqs])
    f = fx.extract(result.extractor, np.concatenate(train_images)).reshape(-1, 25)
    assert np.allclose(f.min(0), 0.1, atol=1e-5) and np.allclose(f.max(0), 0.9, atol=1e-5)


def test_an_extractor_refuses_images_of_another_size(trained):
    _, result = trained
    with pytest.raises(ValueError, match="trained on 24x32 images, got 48x64"):
        fx.extract(result.extractor, np.zeros((3, 48, 64), np.uint8))


def test_a_corrupt_extractor_file_is_a_clear_error(trained, tmp_path):
    _, result = trained
    bad = tmp_path / "bad.npz"
    bad.write_bytes(result.path.read_bytes()[:100])
    with pytest.raises(ArtifactError, match="feature extractor .* corrupt"):
        fx.load(bad)


def test_the_features_stage_logs_per_tool_metrics_figures_and_a_recording(trained):
    cfg, result = trained
    client = mlflow.MlflowClient(tracking_uri=cfg.tracking.uri)
    run = client.get_run(result.run_id)
    assert run.info.status == "FINISHED" and run.data.tags["tba.stage"] == "features"
    m = run.data.metrics
    for t in ("bare", "I", "T", "L", "J", "Y", "C"):
        assert 0 < m[f"features.recon_mse.{t}"] < 0.25
        assert m[f"features.object_pos_error_px.{t}"] >= 0
    assert {"features.recon_mse.train", "features.recon_mse.heldout", "features.object_pos_error_px",
            "features.images_per_s", "features.seconds_per_iteration"} <= set(m)
    curve = client.get_metric_history(result.run_id, "features.curve.heldout_mse")
    assert len(curve) == cfg.features.iterations
    assert curve[-1].value < curve[0].value  # training reduced the held-out error
    figures = {a.path for a in client.list_artifacts(result.run_id, "figures")}
    assert {"figures/recon_T.png", "figures/recon_C.png", "figures/learning_curve.png"} <= figures
    rrd = client.download_artifacts(result.run_id, "recordings/features.rrd")
    rows = entity_rows(rrd)
    assert rows["/L/reconstruction"] == cfg.features.record_sequences * cfg.babble.samples
    assert rows["/T/features"] == rows["/T/image"]
    # the babbling it needed ran as nested runs of the features run
    children = client.search_runs([run.info.experiment_id],
                                  filter_string=f"tags.mlflow.parentRunId = '{result.run_id}'")
    assert sorted(r.data.tags["tba.tool"] for r in children) == sorted(["bare", "I", "T", "L", "J", "Y", "C"])


def test_rerunning_the_features_stage_is_a_cache_hit(trained):
    cfg, result = trained
    again = stage.run(cfg, quiet=True)
    assert again.cache_hit and again.cache_key == result.cache_key
    assert torch.equal(again.extractor.params, result.extractor.params)
    assert all(r.cache_hit for r in again.data.values())


def test_the_som_stage_logs_its_reference_vectors(make_cfg):
    cfg = make_cfg("stage=features", "features=som", "features.eval_tools=[L]")
    result = stage.run(cfg, quiet=True)
    assert result.extractor.kind == "som" and result.extractor.params.shape == (25, 768)
    client = mlflow.MlflowClient(tracking_uri=cfg.tracking.uri)
    figures = {a.path for a in client.list_artifacts(result.run_id, "figures")}
    assert "figures/som_reference_vectors.png" in figures
    f = fx.extract(result.extractor, result.data["L"].arrays["images"])
    assert f.shape[-1] == 25 and np.isfinite(f).all()


def test_features_config_mistakes_are_named(make_cfg):
    with pytest.raises(ConfigError, match="som.rows . som.cols"):
        stage.validate(make_cfg("features=som", "features.n_features=16"))
    with pytest.raises(ConfigError, match="unknown tool 'spoon'.*bare"):
        stage.validate(make_cfg("features.tools=[bare,spoon]"))
    with pytest.raises(ConfigError, match="features.optimizer"):
        stage.validate(make_cfg("features.optimizer=sgd"))
