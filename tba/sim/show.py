"""What a babbling data set looks like: a contact sheet of frames and a Rerun recording of a
few sequences (frames, joints against set-points, contact, the scene in 3-D)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from tba import figures


def contact_sheet(path: Path, arrays: dict[str, np.ndarray], rows: int, period_s: float, title: str,
                  cols: int = 6) -> Path:
    """A labelled grid of frames: evenly spaced sequences down, evenly spaced samples across."""
    images = arrays["images"]
    n, t = images.shape[:2]
    seqs = np.unique(np.linspace(0, n - 1, min(rows, n)).round().astype(int))
    steps = np.unique(np.linspace(0, t - 1, min(cols, t)).round().astype(int))
    return figures.labelled_grid(path, images[seqs][:, steps], [f"sequence {i}" for i in seqs],
                                 [f"t = {k * period_s:.1f} s" for k in steps], title)


def record(path: Path, cfg, arrays: dict[str, np.ndarray], meta: dict, run_id: str) -> Path:
    """Rerun recording of a few sequences: camera frames with the object's pixel, joint
    angles against their set-points, contact, and the arm, tool and object in 3-D."""
    import rerun as rr

    from tba.recording import close_recording, log_geoms, open_recording, scene_poser

    model, data, pose = scene_poser(cfg)
    names = meta["joint_names"]
    n, t = arrays["joints"].shape[:2]
    seqs = np.unique(np.linspace(0, n - 1, min(cfg.tracking.record_sequences, n)).round().astype(int))

    rec = open_recording(path, run_id, f"babble {cfg.tool.name}")
    try:
        log_geoms(rec, model, data, static=True)
        for i in seqs:
            for k in range(t):
                rec.set_time("frame", sequence=int(i) * t + k)
                rec.set_time("time", duration=k * cfg.babble.sample_period_s)
                if k == 0:
                    rec.log("log", rr.TextLog(f"sequence {i} (initial pose {arrays['pose_index'][i]})"))
                rec.log("camera/image", rr.Image(arrays["images"][i, k]))
                rec.log("camera/object", rr.Points2D([arrays["object_px"][i, k]], radii=0.5))
                for j, name in enumerate(names):
                    rec.log(f"joints/{name}", rr.Scalars(float(arrays["joints"][i, k, j])))
                    rec.log(f"targets/{name}", rr.Scalars(float(arrays["targets"][i, k, j])))
                rec.log("contact", rr.Scalars(float(arrays["contact"][i, k])))
                pose(arrays["joints"][i, k], arrays["object_pos"][i, k], arrays["object_quat"][i, k])
                log_geoms(rec, model, data)
                rec.log("scene/object_path", rr.LineStrips3D([arrays["object_pos"][i, :k + 1]], radii=0.003))
    finally:
        close_recording(rec)
    return path
