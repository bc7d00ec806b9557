"""Feature extractors: SOM ordering, extractor files, and the features stage end to end."""

from __future__ import annotations

import mlflow
import numpy as np
import pytest
import torch
from hydra.errors import ConfigCompositionException

from tba import pipeline, tracking
from tba.artifacts import ArtifactError
from tba.config import ConfigError
from tba.features import extractor as fx
from tba.features import autoencoder, probe, som
from tba.features import train as features_train
from tba.recording import entity_rows
from tba.validate import validate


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
def trained(tiny_pipeline):
    """The tiny pipeline's DNN-HF features run (babbling bare, I, T and the unseen L, C)."""
    cfg, tools = tiny_pipeline
    return cfg, tools.body.features


def test_extract_save_load_extract_gives_identical_features(trained, tmp_path):
    cfg, result = trained
    images = result.data["T"].arrays["images"]
    before = fx.extract(result.extractor, images)
    fx.save(tmp_path / "ex.npz", result.extractor)
    again = fx.extract(fx.load(tmp_path / "ex.npz"), images)
    assert before.shape == (*images.shape[:2], 25) and before.dtype == np.float32
    assert np.array_equal(before, again)
    # every feature spans exactly [0.1, 0.9] on the training images (held-out sequences excluded)
    train_seqs, _ = features_train.split(cfg, result.arrays)
    train_images = np.concatenate([result.data[t].arrays["images"][s] for t, s in train_seqs.items()])
    f = fx.extract(result.extractor, train_images).reshape(-1, 25)
    assert np.allclose(f.min(0), 0.1, atol=1e-5) and np.allclose(f.max(0), 0.9, atol=1e-5)


def test_decoding_extracted_features_gives_the_reconstruction(trained):
    _, result = trained
    images = result.data["I"].arrays["images"][0]
    ex = result.extractor
    assert np.allclose(fx.decode(ex, fx.extract(ex, images)), fx.reconstruct(ex, images), atol=1e-5)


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
    m = tracking.run_metrics(client, result.run_id)
    train_seqs, heldout = features_train.split(cfg, result.arrays)
    mean = np.concatenate([result.data[t].arrays["images"][s] for t, s in train_seqs.items()]).mean((0, 1)) / 255
    for t in ("bare", "I", "T", "L", "C"):
        images = result.data[t].arrays["images"][heldout[t]] / 255.0
        assert m[f"features.mean_image_mse.{t}"] == pytest.approx(((images - mean) ** 2).mean(), rel=1e-5)
        assert m[f"features.recon_mse.{t}"] == pytest.approx(
            ((fx.reconstruct(result.extractor, images * 255) - images) ** 2).mean(), rel=1e-4)
    # the probe's baseline: always answering the object's mean training position
    usual = np.concatenate([result.data[t].arrays["object_px"][s].reshape(-1, 2) for t, s in train_seqs.items()]).mean(0)
    px = result.data["L"].arrays["object_px"][heldout["L"]].reshape(-1, 2)
    assert m["features.object_pos_usual_place_px.L"] == pytest.approx(np.linalg.norm(px - usual, axis=1).mean())
    assert {"features.recon_vs_mean", "features.images_per_s", "features.tool_id_accuracy.trained",
            "features.tool_id_brightness_accuracy.all", "data.outcome_differs.I.T"} <= set(m)
    curve = client.get_metric_history(result.run_id, "features.curve.heldout_mse")
    assert len(curve) == cfg.features.adam.epochs
    assert curve[-1].value < curve[0].value  # training reduced the held-out error
    figures = {a.path for a in client.list_artifacts(result.run_id, "figures")}
    assert {"figures/recon_T.png", "figures/recon_C.png", "figures/learning_curve.png"} <= figures
    rrd = client.download_artifacts(result.run_id, "recordings/features.rrd")
    rows = entity_rows(rrd)
    assert rows["/L/reconstruction"] == cfg.features.record_sequences * cfg.babble.samples
    assert rows["/T/features"] == rows["/T/image"]


def test_the_autoencoder_reconstructs_better_than_the_mean_image(make_cfg):
    # 6 sequences per pose: with the tiny scale's 2 the 108 training images cannot generalise
    cfg = make_cfg("stage=features", "features.optimizer=adam", "features.adam.epochs=100", "features.adam.lr=3e-3",
                   "features.eval_tools=[L]", "babble.sequences_per_pose=6")
    m = pipeline.run("features", cfg, quiet=True).metrics
    for t in ("bare", "I", "T", "L"):
        assert m[f"features.recon_mse.{t}"] < 0.8 * m[f"features.mean_image_mse.{t}"], t


def test_rerunning_the_features_stage_is_a_cache_hit(trained):
    cfg, result = trained
    feature_cfg = cfg.copy()
    feature_cfg.stage = "features"
    again = pipeline.run("features", feature_cfg, quiet=True)
    assert again.cache_hit and again.cache_key == result.cache_key
    assert torch.equal(again.extractor.params, result.extractor.params)
    # evaluating another tool reuses the trained extractor
    more = feature_cfg.copy()
    more.features.eval_tools = ["L", "C", "J"]
    other = pipeline.run("features", more, quiet=True)
    assert not other.cache_hit and other.cache_key == result.cache_key and "features.recon_mse.J" in other.metrics
    assert torch.equal(other.extractor.params, result.extractor.params)


@pytest.fixture(scope="module")
def own_babbling(tmp_path_factory) -> str:
    """A cache for this file's own features runs (SOM, HF): their babbling of bare, I, T and L is made once."""
    return str(tmp_path_factory.mktemp("features") / "cache")


def test_the_som_stage_logs_its_reference_vectors_and_decodes_its_features(make_cfg, own_babbling):
    cfg = make_cfg("stage=features", "features=som", "features.eval_tools=[L]", f"paths.cache={own_babbling}")
    result = pipeline.run("features", cfg, quiet=True)
    assert not result.cache_hit and result.extractor.kind == "som" and result.extractor.params.shape == (25, 768)
    client = mlflow.MlflowClient(tracking_uri=cfg.tracking.uri)
    figures = {a.path for a in client.list_artifacts(result.run_id, "figures")}
    assert "figures/som_reference_vectors.png" in figures
    f = fx.extract(result.extractor, result.data["L"].arrays["images"])
    assert f.shape[-1] == 25 and np.isfinite(f).all()
    som, images = result.extractor, result.data["I"].arrays["images"][0]
    assert np.allclose(fx.decode(som, fx.extract(som, images)), fx.reconstruct(som, images), atol=1e-4)


def test_features_config_mistakes_are_named(make_cfg):
    with pytest.raises(ConfigError, match="som.rows . features.som.cols"):
        validate(make_cfg("features=som", "features.n_features=16"))
    with pytest.raises(ConfigError, match="unknown tool 'spoon'.*bare"):
        validate(make_cfg("features.tools=[bare,spoon]"))
    with pytest.raises(ConfigCompositionException, match="features.optimizer"):
        make_cfg("features.optimizer=sgd")
    with pytest.raises(ConfigError, match="object_weight=3.0 weights the object's pixels.*features.optimizer=hf"):
        validate(make_cfg("features.optimizer=hf", "features.adam.object_weight=3"))


def test_the_object_weight_counts_the_white_objects_pixels_that_many_times_more():
    x = torch.tensor([[0.4, 0.85, 1.0, 0.4]])  # desk, hand, object, desk
    z = torch.zeros_like(x)  # every pixel predicted at 0.5
    each = torch.nn.functional.binary_cross_entropy_with_logits(z, x, reduction="none")[0]
    plain, weighted = autoencoder.loss_from_logits(z, x), autoencoder.loss_from_logits(z, x, object_weight=4.0)
    assert plain == pytest.approx(float(each.sum()))
    assert weighted - plain == pytest.approx(4.0 * float(each[2]))  # the object's pixel alone, not the hand's


def test_the_tool_identity_probe_finds_a_planted_tool_and_nothing_in_shuffled_labels():
    from tba.features import evaluate as fe

    rng = np.random.default_rng(0)
    tools = np.repeat(["bare", "I", "T"], 400)
    code = {"bare": [0, 0], "I": [1, 0], "T": [0, 1]}
    feats = np.array([code[t] for t in tools], float) + rng.normal(0, 0.2, (len(tools), 2))
    feats = np.hstack([feats, rng.normal(size=(len(tools), 8))])  # plus uninformative features
    fit, test = np.arange(len(tools)) % 4 != 0, np.arange(len(tools)) % 4 == 0
    for nonlinear in (False, True):
        assert fe.classify(feats[fit], tools[fit], feats[test], tools[test], nonlinear) > 0.9
        shuffled = rng.permutation(tools)
        assert fe.classify(feats[fit], shuffled[fit], feats[test], shuffled[test], nonlinear) < 0.45


def test_the_moved_object_probe_beats_the_start_only_when_the_features_carry_the_position():
    from tba.features import evaluate as fe

    rng = np.random.default_rng(1)
    n, t = 60, 10
    start = rng.uniform(5, 25, (n, 1, 2))
    px = start + np.cumsum(rng.normal(0, 1.0, (n, t, 2)), axis=1) * (np.arange(t) > 3)[None, :, None]
    px[:, 0] = start[:, 0]
    arrays = {"object_px": px.astype(np.float32)}
    idx, moved, starts = fe.moved_frames(arrays, np.arange(n))
    assert len(idx) and np.all(np.linalg.norm(moved - starts, axis=1) >= fe.MOVED_PX)
    carrying = px.reshape(-1, 2) + rng.normal(0, 0.2, (n * t, 2))  # features that hold the position
    blind = rng.normal(size=(n * t, 2))
    for feats, ok in ((carrying, True), (blind, False)):
        f = feats.reshape(n, t, 2)
        model = fe.mlp("regressor").fit(f[: n // 2].reshape(-1, 2), px[: n // 2].reshape(-1, 2))
        i2, m2, s2 = fe.moved_frames(arrays, np.arange(n // 2, n))
        err = np.linalg.norm(model.predict(f[i2[:, 0], i2[:, 1]]) - m2, axis=1).mean()
        base = np.linalg.norm(m2 - s2, axis=1).mean()
        assert (err < 0.5 * base) == ok, (err, base)


def test_the_hessian_free_extractor_logs_why_cg_stopped(make_cfg, own_babbling):
    cfg = make_cfg("stage=features", "features.optimizer=hf", "features.eval_tools=[L]", f"paths.cache={own_babbling}")
    result = pipeline.run("features", cfg, quiet=True)
    assert not result.cache_hit
    m = result.metrics
    assert m["features.hf_iterations"] == cfg.features.hf.iterations and m["features.seconds_per_iteration"] > 0
    assert sum(m[f"features.hf_cg_stop.{why}"] for why in ("progress", "max_cg", "curvature")) == pytest.approx(1.0)
    client = mlflow.MlflowClient(tracking_uri=cfg.tracking.uri)
    assert len(client.get_metric_history(result.run_id, "features.curve.cg_stop")) == cfg.features.hf.iterations


@pytest.mark.slow  # 20 s of HF iterations
def test_hf_leaves_the_mean_image_plateau_where_the_settings_before_it_stalled(make_cfg):
    # real babbling images, a small autoencoder, 50 HF iterations: the settings before
    # issue 8 (logistic code layer, lambda 1, full-batch gradient) barely leave the error of
    # predicting the mean image; the defaults (linear code, lambda 10, mini-batches) do
    from tba.features import train

    images = []
    for tool in ("bare", "I", "T"):
        cfg = make_cfg(f"tool={tool}", "babble.sequences_per_pose=10")
        images.append(pipeline.run("babble", cfg, quiet=True).arrays["images"].reshape(-1, 768))
    x = torch.tensor(np.concatenate(images), dtype=torch.float32) / 255
    x = x[torch.randperm(len(x), generator=torch.Generator().manual_seed(0))]
    train_x, held_x = x[:500], x[500:]
    mean_mse = ((held_x - train_x.mean(0)) ** 2).mean().item()
    ratio = {}
    for name, overrides in (("before", ["features.linear_code=false", "features.hf.damping=1.0",
                                        "features.hf.grad_batch=0"]),
                            ("defaults", ["features.hf.grad_batch=250"])):
        fc = make_cfg("features.optimizer=hf", "features.hf.iterations=50", "features.hf.curv_batch=100",
                      "features.hf.precond_cases=64", "features.hidden=[64,32]", *overrides).features
        _, _, curve = train.train_dnn(fc, train_x, held_x)
        ratio[name] = [row["heldout_mse"] / mean_mse for row in curve]
    # the mean image's error is 1: "before" creeps down from it (0.89 after 50 iterations
    # here), the defaults pass 0.8 within about 35
    assert min(ratio["before"]) > 0.85, ratio["before"]
    assert min(ratio["defaults"]) < 0.75, ratio["defaults"]


def test_image_grids_name_their_rows_and_columns(tmp_path):
    from PIL import Image

    from tba import figures

    tiles = np.random.default_rng(0).integers(0, 255, (2, 3, 24, 32), dtype=np.uint8)
    with pytest.raises(ValueError, match="2 row and 3 column labels"):
        figures.labelled_grid(tmp_path / "bad.png", tiles, ["a"], ["t1", "t2", "t3"])
    path = figures.labelled_grid(tmp_path / "ok.png", tiles, ["image", "reconstruction"], ["t1", "t2", "t3"], "title")
    bare = figures.grid(tiles)
    width, height = Image.open(path).size
    assert width > bare.shape[1] and height > bare.shape[0]  # room for the labels and the title


def _planted_blobs(n: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """n 24x32 images of a white 3x3 square on a mid-gray desk, at random places: (images, (u, v) px)."""
    rng = np.random.default_rng(seed)
    px = rng.uniform([3, 3], [29, 21], size=(n, 2))
    images = np.full((n, 24, 32), 100, np.uint8)
    for im, (u, v) in zip(images, np.round(px).astype(int)):
        im[v - 1:v + 2, u - 1:u + 2] = 255
    return images, np.round(px)


def test_the_spatial_autoencoders_keypoints_follow_a_planted_object(make_cfg):
    from tba.features import train

    cfg = make_cfg("features=spatial", "features.spatial.epochs=25", "features.spatial.keypoints=2",
                   "features.n_features=4", "features.spatial.batch=32")
    validate(cfg)
    images, px = _planted_blobs(600, seed=0)
    x = fx.as_pixels(images, (24, 32))
    params, arch, curve = train.train_spatial(cfg.features, x[:500], x[500:], (24, 32))
    assert curve[-1]["heldout_mse"] < 0.5 * curve[0]["heldout_mse"]
    ex = fx.fit("spatial", params, [], 0.0, (24, 32), x[:500], arch=arch)
    f = fx.extract(ex, images)
    assert f.shape == (600, 4) and f.min() >= 0 and f.max() <= 1
    # one keypoint sits on the square: a linear map of the features places it within a pixel
    lin = np.c_[f[:500], np.ones(500)]
    w = np.linalg.lstsq(lin, px[:500], rcond=None)[0]
    err = np.linalg.norm(np.c_[f[500:], np.ones(100)] @ w - px[500:], axis=1)
    usual = np.linalg.norm(px[500:] - px[:500].mean(0), axis=1)
    assert np.median(err) < 1.0 < 0.2 * np.median(usual), (np.median(err), np.median(usual))
    # the decoder redraws the square where the features say it is
    back = fx.decode(ex, f[500:510])
    peak = np.array([np.unravel_index(b.argmax(), b.shape)[::-1] for b in back])
    assert np.abs(peak - px[500:510]).max() <= 1
    assert np.allclose(back, fx.reconstruct(ex, images[500:510]), atol=1e-5)


def _arm_and_object(n: int, seed: int):
    """Gray frames with a 6x6 block of the arm's gray (0.85) and a 3x3 white object, each
    placed at random: (images (n, 24, 32), object px (n, 2), arm px (n, 2))."""
    rng = np.random.default_rng(seed)
    obj, arm = rng.uniform([3, 3], [29, 21], size=(n, 2)), rng.uniform([4, 4], [28, 20], size=(n, 2))
    images = np.full((n, 24, 32), 100, np.uint8)
    for im, (u, v), (a, b) in zip(images, np.round(obj).astype(int), np.round(arm).astype(int)):
        im[b - 3:b + 3, a - 3:a + 3] = 217
        im[v - 1:v + 2, u - 1:u + 2] = 255
    return images, np.round(obj), np.round(arm)


@pytest.mark.slow  # 11-26 s: kept out of the default suite's 5 minutes
@pytest.mark.parametrize("weight, follows", [(0.0, "arm"), (100.0, "object")])
def test_the_spatial_object_weight_puts_the_one_keypoint_on_the_small_white_object(make_cfg, weight, follows):
    """One keypoint and two moving things: unweighted, the loss pays most for the arm's 36
    pixels; with the object's 9 pixels weighted (features.spatial.object_weight) it follows the object."""
    from tba.features import train

    cfg = make_cfg("features=spatial", "features.spatial.epochs=25", "features.spatial.keypoints=1",
                   "features.n_features=2", "features.spatial.batch=32", f"features.spatial.object_weight={weight}")
    images, obj, arm = _arm_and_object(600, seed=0)
    x = fx.as_pixels(images, (24, 32))
    params, arch, _ = train.train_spatial(cfg.features, x[:500], x[500:], (24, 32))
    f = fx.extract(fx.fit("spatial", params, [], 0.0, (24, 32), x[:500], arch=arch), images)
    lin = lambda g: np.c_[g, np.ones(len(g))]  # noqa: E731
    miss = {name: np.median(np.linalg.norm(lin(f[500:]) @ np.linalg.lstsq(lin(f[:500]), px[:500], rcond=None)[0]
                                           - px[500:], axis=1))
            for name, px in (("object", obj), ("arm", arm))}
    other = "arm" if follows == "object" else "object"
    assert miss[follows] < 1.0 and miss[other] > 4.0, miss


def test_the_spatial_features_stage_trains_saves_and_reloads_its_extractor(make_cfg, tmp_path):
    cfg = make_cfg("stage=features", "features=spatial", "features.eval_tools=[L]")
    result = pipeline.run("features", cfg, quiet=True)
    ex = result.extractor
    assert ex.kind == "spatial" and ex.n_features == 24 and ex.arch["keypoints"] == 12
    images = result.data["L"].arrays["images"]
    f = fx.extract(ex, images)
    fx.save(tmp_path / "ex.npz", ex)
    assert np.array_equal(fx.extract(fx.load(tmp_path / "ex.npz"), images), f)
    dnn_key = pipeline.key("features", make_cfg("stage=features", "features.eval_tools=[L]"))
    assert result.cache_key != dnn_key
    # the loss it minimises falls (the held-out pixel error need not: it weighs the object alike)
    curve = mlflow.MlflowClient(tracking_uri=cfg.tracking.uri).get_metric_history(result.run_id,
                                                                                   "features.curve.train_loss")
    assert len(curve) == cfg.features.spatial.epochs and curve[-1].value < curve[0].value
    with pytest.raises(ConfigError, match=r"features.n_features=25 must equal 2 \* features.spatial.keypoints = 24"):
        validate(make_cfg("features=spatial", "features.n_features=25"))
