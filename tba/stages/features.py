"""Stage `features`: train (or find cached) the image feature extractor (DESIGN.md section 5).

Needs the babbling data of features.tools (trained on) and features.eval_tools (evaluated
only), which it runs or reuses through the babble stage. Held out of training: a seeded
features.heldout_fraction of each trained tool's sequences, and every unseen tool. Logs the
reconstruction error per tool, the linear probe's object-position error, the learning
curve, reconstruction grids, the SOM's reference vectors and a Rerun recording.
"""

from __future__ import annotations

import json
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Optional

import numpy as np
import torch

from tba import artifacts, cache, figures, tracking
from tba.config import ConfigError, to_container
from tba.features import extractor as fx
from tba.features import probe, train
from tba.sim import babble as sim_babble
from tba.sim.dataset import split_sequences
from tba.sim.tools import load_tool
from tba.stages import babble as babble_stage

STAGE = "features"
VERSION = 1


@dataclass
class FeaturesResult:
    extractor: fx.Extractor
    path: Path
    cache_key: str
    cache_hit: bool
    run_id: str
    metrics: dict
    data: dict  # tool -> BabbleResult


def tool_cfg(cfg, name: str, key: str):
    """cfg with `tool` set to tool `name` (cfg.tool itself when it is that tool, overrides kept)."""
    c = cfg.copy()
    if cfg.tool.name != name:
        c.tool = load_tool(name, key)
    return c


def validate(cfg) -> None:
    f = cfg.features
    if f.kind not in ("dnn", "som"):
        raise ConfigError(f"features.kind must be 'dnn' or 'som', got {f.kind!r}")
    if f.kind == "dnn" and f.optimizer not in ("hf", "adam"):
        raise ConfigError(f"features.optimizer must be 'hf' or 'adam', got {f.optimizer!r}")
    if f.kind == "som" and f.n_features != f.som.rows * f.som.cols:
        raise ConfigError(f"features.n_features={f.n_features} must equal som.rows * som.cols = "
                          f"{f.som.rows * f.som.cols} for a SOM")
    if not f.tools:
        raise ConfigError("features.tools is empty: name the tools whose images train the extractor")
    if not 0.0 < f.heldout_fraction < 1.0:
        raise ConfigError(f"features.heldout_fraction must lie in (0, 1), got {f.heldout_fraction}")
    for key, names in (("features.tools", f.tools), ("features.eval_tools", f.eval_tools)):
        for name in names:
            babble_stage.validate(tool_cfg(cfg, name, key))
    if f.iterations < 1:
        raise ConfigError("features.iterations must be >= 1")


def cache_payload(cfg, babble_keys: dict[str, str]) -> dict:
    f = to_container(cfg.features)
    for k in ("record_sequences", "eval_every", "eval_tools"):  # evaluation only
        f.pop(k)
    if f["kind"] == "som":  # the DNN's settings cannot change a SOM
        for k in ("hidden", "optimizer", "init", "hf", "adam"):
            f.pop(k)
    return {"features": f, "train_data": {t: babble_keys[t] for t in cfg.features.tools}}


def _babble(cfg, names: list[str], parent: str) -> dict:
    """Run or reuse babbling for each tool, sharing one worker pool among those not cached."""
    results, pool = {}, None
    try:
        for name in names:
            c = tool_cfg(cfg, name, "features.tools")
            entry = cache.entry(cfg.paths.cache, babble_stage.STAGE, babble_stage.cache_key(c))
            if pool is None and not (entry / "dataset.npz").exists() and sim_babble.worker_count(c.babble) > 1:
                pool = sim_babble.make_pool(sim_babble.worker_count(c.babble))
            results[name] = babble_stage.run(c, pool=pool, quiet=True, parent=parent)
    finally:
        if pool is not None:
            pool.shutdown()
    return results


def _train(cfg, train_x: torch.Tensor, held_x: torch.Tensor, sr) -> tuple[fx.Extractor, list[dict]]:
    f = cfg.features
    shape = (cfg.scene.camera.height, cfg.scene.camera.width)

    def report(row: dict) -> None:
        tracking.log_metrics(sr, {"features.curve.train_loss": row["train_loss"],
                                  "features.curve.heldout_mse": row["heldout_mse"],
                                  "features.curve.seconds": row["seconds"],
                                  "features.curve.epochs": row["epochs"]}, step=row["step"])
        print(f"  features {f.kind}{'/' + f.optimizer if f.kind == 'dnn' else ''}: step {row['step']}, "
              f"{row['seconds']:.1f} s, train loss {row['train_loss']:.4g}, held-out mse {row['heldout_mse']:.5f}",
              flush=True)

    if f.kind == "som" and len(train_x) < f.som.rows * f.som.cols:
        raise ConfigError(f"a {f.som.rows}x{f.som.cols} SOM needs at least {f.som.rows * f.som.cols} training "
                          f"images, the training sequences hold {len(train_x)}: babble more "
                          f"(babble.sequences_per_pose) or shrink features.som.rows/cols")
    torch.manual_seed(f.seed)
    if f.kind == "dnn":
        theta, lay, curve = train.train_dnn(f, train_x, held_x, report)
        ex = fx.fit("dnn", theta, lay, 0.0, shape, train_x)
    else:
        w, tau, curve = train.train_som(f, train_x, held_x, report)
        ex = fx.fit("som", w, [], tau, shape, train_x)
    return ex, curve


def evaluate(ex: fx.Extractor, data: dict, trained: list[str], heldout: dict[str, np.ndarray],
             train_seqs: dict[str, np.ndarray]) -> dict[str, float]:
    """Reconstruction error per tool and the linear probe's object-position error."""
    m: dict[str, float] = {}

    def mse(images: np.ndarray) -> float:
        return float(((fx.reconstruct(ex, images) - images / 255.0) ** 2).mean())

    train_feats, train_px, train_err = [], [], []
    for t in trained:
        a = data[t].arrays
        seq = train_seqs[t]
        train_feats.append(fx.extract(ex, a["images"][seq]).reshape(-1, ex.n_features))
        train_px.append(a["object_px"][seq].reshape(-1, 2))
        train_err.append(mse(a["images"][seq]))
    m["features.recon_mse.train"] = float(np.mean(train_err))
    w = probe.fit(np.concatenate(train_feats), np.concatenate(train_px))
    m["features.object_pos_error_px.train"] = probe.error_px(w, np.concatenate(train_feats), np.concatenate(train_px))
    held_errs, held_px = [], []
    for t, seq in heldout.items():
        a = data[t].arrays
        images = a["images"][seq]
        m[f"features.recon_mse.{t}"] = mse(images)
        feats = fx.extract(ex, images).reshape(-1, ex.n_features)
        m[f"features.object_pos_error_px.{t}"] = probe.error_px(w, feats, a["object_px"][seq].reshape(-1, 2))
        if t in trained:
            held_errs.append(m[f"features.recon_mse.{t}"])
            held_px.append(m[f"features.object_pos_error_px.{t}"])
    m["features.recon_mse.heldout"] = float(np.mean(held_errs))
    m["features.object_pos_error_px"] = float(np.mean(held_px))
    unseen = [t for t in heldout if t not in trained]
    if unseen:
        m["features.recon_mse.unseen"] = float(np.mean([m[f"features.recon_mse.{t}"] for t in unseen]))
        m["features.object_pos_error_px.unseen"] = float(
            np.mean([m[f"features.object_pos_error_px.{t}"] for t in unseen]))
    return m


def recon_grid(ex: fx.Extractor, images: np.ndarray) -> np.ndarray:
    """Originals (top row) over reconstructions (bottom row), uint8."""
    return figures.grid(np.stack([images, figures.to_uint8(fx.reconstruct(ex, images))]))


def som_sheet(ex: fx.Extractor, rows: int, cols: int) -> np.ndarray:
    """The SOM's reference vectors as images, laid out as the map (the paper's Figs 10-11)."""
    return figures.grid(figures.to_uint8(ex.params.numpy().reshape(rows, cols, *ex.image_shape)), zoom=3)


def curve_figure(path: Path, curve: list[dict], label: str) -> Path:
    plt = figures.pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(9, 3.2))
    for ax, x in zip(axes, ("seconds", "epochs")):
        ax.plot([r[x] for r in curve], [r["heldout_mse"] for r in curve], marker=".")
        ax.set_xlabel("wall-clock seconds" if x == "seconds" else "epochs (images seen / training set)")
        ax.set_ylabel("held-out reconstruction MSE")
        ax.set_yscale("log")
        ax.grid(alpha=0.3)
    fig.suptitle(label)
    fig.tight_layout()
    return figures.save_figure(path, fig)


def record(path: Path, ex: fx.Extractor, data: dict, heldout: dict, sequences: int, run_id: str) -> Path:
    import rerun as rr

    from tba.recording import close_recording, open_recording

    rec = open_recording(path, run_id, "features")
    try:
        frame = 0
        for t, seq in heldout.items():
            images = data[t].arrays["images"]
            for i in seq[:sequences]:
                feats = fx.extract(ex, images[i])
                recon = figures.to_uint8(fx.reconstruct(ex, images[i]))
                for k in range(len(images[i])):
                    rec.set_time("frame", sequence=frame)
                    rec.log(f"{t}/image", rr.Image(images[i, k]))
                    rec.log(f"{t}/reconstruction", rr.Image(recon[k]))
                    rec.log(f"{t}/features", rr.BarChart(feats[k]))
                    frame += 1
    finally:
        close_recording(rec)
    return path


def run(cfg, quiet: bool = False, parent: Optional[str] = None) -> FeaturesResult:
    validate(cfg)
    f = cfg.features
    trained, unseen = list(f.tools), [t for t in f.eval_tools if t not in f.tools]
    babble_keys = {t: babble_stage.cache_key(tool_cfg(cfg, t, "features.tools")) for t in trained + unseen}
    key = cache.key(STAGE, VERSION, cache_payload(cfg, babble_keys))
    entry = cache.entry(cfg.paths.cache, STAGE, key)
    path = entry / "extractor.npz"
    with tracking.stage_run(cfg, STAGE, key, run_name=f"features-{f.kind}", parent=parent) as sr:
        data = _babble(cfg, trained + unseen, sr.run_id)
        train_seqs, heldout = {}, {}
        for t in trained:
            train_seqs[t], heldout[t] = split_sequences(data[t].arrays["images"].shape[0], f.heldout_fraction, f.seed)
        for t in unseen:
            heldout[t] = np.arange(data[t].arrays["images"].shape[0])
        hit = path.exists()
        if hit:
            ex = fx.load(path)
            curve = json.loads((entry / "curve.json").read_text())
        else:
            artifacts.remove_stale_temporaries(entry)
            ex_shape = (cfg.scene.camera.height, cfg.scene.camera.width)
            to_x = lambda t, s: fx.as_pixels(data[t].arrays["images"][s], ex_shape)  # noqa: E731
            train_x = torch.cat([to_x(t, train_seqs[t]) for t in trained])
            held_x = torch.cat([to_x(t, heldout[t]) for t in trained])
            ex, curve = _train(cfg, train_x, held_x, sr)
            artifacts.write_text(entry / "curve.json", json.dumps(curve))
            fx.save(path, ex)
        sr.client.set_tag(sr.run_id, "tba.cache_hit", str(hit).lower())
        sr.client.set_tag(sr.run_id, "tba.extractor", str(path))
        metrics = evaluate(ex, data, trained, heldout, train_seqs)
        metrics["features.train_seconds"] = curve[-1]["seconds"]
        metrics["features.train_epochs"] = curve[-1]["epochs"]
        if f.kind == "dnn" and f.optimizer == "hf":
            metrics["features.seconds_per_iteration"] = curve[-1]["seconds"] / curve[-1]["step"]
        probe_images = data[trained[0]].arrays["images"].reshape(-1, *ex.image_shape)
        start = time.perf_counter()
        fx.extract(ex, probe_images)
        metrics["features.images_per_s"] = len(probe_images) / (time.perf_counter() - start)
        tracking.log_metrics(sr, metrics)
        for t, seq in heldout.items():
            imgs = data[t].arrays["images"][seq]
            pick = imgs.reshape(-1, *ex.image_shape)[np.linspace(0, imgs.shape[0] * imgs.shape[1] - 1, 8).astype(int)]
            png = figures.save_png(sr.files / f"recon_{t}.png", recon_grid(ex, pick))
            tracking.log_artifact(sr, png, "figures")
        if f.kind == "som":
            png = figures.save_png(sr.files / "som_reference_vectors.png", som_sheet(ex, f.som.rows, f.som.cols))
            tracking.log_artifact(sr, png, "figures")
        label = f"{f.kind}" + (f" / {f.optimizer}" if f.kind == "dnn" else "")
        tracking.log_artifact(sr, curve_figure(sr.files / "learning_curve.png", curve, label), "figures")
        rrd = record(sr.files / "features.rrd", ex, data, heldout, f.record_sequences, sr.run_id)
        tracking.log_artifact(sr, rrd, "recordings")
    if not quiet:
        print(f"features {label}: {ex.n_features} features from {len(trained)} tools' images"
              f"{' (cache hit)' if hit else ''}; held-out recon mse {metrics['features.recon_mse.heldout']:.5f}, "
              f"unseen {metrics.get('features.recon_mse.unseen', float('nan')):.5f}; object position probe "
              f"{metrics['features.object_pos_error_px']:.2f} px")
        print(f"  extractor  {path}")
        print(f"  MLflow     {tracking.describe(sr)}")
        print(f"  recording  {rrd}  (view: rerun {rrd})")
    return FeaturesResult(ex, path, key, hit, sr.run_id, metrics, data)
