"""What the features stage shows besides its metrics: the extractor's speed, reconstructions
of held-out frames per tool, the SOM's reference vectors as the map, the learning curve and a
Rerun recording of images, reconstructions and features."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from tba import figures
from tba.config import Kind
from tba.features import extractor as fx
from tba.features import train


def speed(ex: fx.Extractor, images: np.ndarray, curve: list[dict], f) -> dict[str, float]:
    import time

    flat = images.reshape(-1, *ex.image_shape)
    start = time.perf_counter()
    fx.extract(ex, flat)
    m = {"features.images_per_s": len(flat) / (time.perf_counter() - start),
         "features.train_seconds": curve[-1]["seconds"], "features.train_epochs": curve[-1]["epochs"]}
    if f.kind == Kind.dnn and f.optimizer == "hf":
        m["features.seconds_per_iteration"] = curve[-1]["seconds"] / curve[-1]["step"]
        m["features.hf_iterations"] = float(curve[-1]["step"])
        for i, why in enumerate(train.CG_STOPS):  # why CG stopped, over the logged iterations
            m[f"features.hf_cg_stop.{why}"] = float(np.mean([r["cg_stop"] == i for r in curve]))
    return m


def draw(output, run_id: str, ex: fx.Extractor, cfg, data: dict, heldout: dict, curve: list[dict],
         label: str) -> None:
    """Reconstructions per tool, the SOM's map, the learning curve and a recording, under
    output(folder, name)."""
    for t, seq in heldout.items():
        imgs = data[t].arrays["images"][seq]
        pick = imgs.reshape(-1, *ex.image_shape)[np.linspace(0, imgs.shape[0] * imgs.shape[1] - 1, 8).astype(int)]
        figures.labelled_grid(output("figures", f"recon_{t}.png"), recon_tiles(ex, pick),
                              ["held-out image", "reconstruction"], [f"frame {i + 1}" for i in range(len(pick))],
                              f"{label} features, tool {t}: 8 held-out frames and their reconstructions")
    if cfg.features.kind == Kind.som:
        r, c = cfg.features.som.rows, cfg.features.som.cols
        figures.labelled_grid(output("figures", "som_reference_vectors.png"), som_tiles(ex, r, c),
                              [f"map row {i}" for i in range(r)], [f"map column {j}" for j in range(c)],
                              "the SOM's reference vectors, laid out as the map", zoom=3)
    curve_figure(output("figures", "learning_curve.png"), curve, label)
    record(output("recordings", "features.rrd"), ex, data, heldout, cfg.features.record_sequences, run_id)


def recon_tiles(ex: fx.Extractor, images: np.ndarray) -> np.ndarray:
    """(2, N, H, W) uint8: originals over their reconstructions."""
    return np.stack([images, figures.to_uint8(fx.reconstruct(ex, images))])


def som_tiles(ex: fx.Extractor, rows: int, cols: int) -> np.ndarray:
    """(rows, cols, H, W) uint8: the SOM's reference vectors as images, laid out as the map
    (the paper's Figs 10-11)."""
    return figures.to_uint8(ex.params.numpy().reshape(rows, cols, *ex.image_shape))


def curve_figure(path: Path, curve: list[dict], label: str) -> Path:
    held = [r["heldout_mse"] for r in curve]
    return figures.learning_curve(path, [([r["seconds"] for r in curve], held, "wall-clock seconds"),
                                         ([r["epochs"] for r in curve], held, "epochs (images seen / training set)")],
                                  "held-out reconstruction MSE", label)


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
