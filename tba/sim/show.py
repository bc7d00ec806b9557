"""What a babbling data set looks like: a contact sheet of frames and a Rerun recording of a
few sequences (frames, joints against set-points, contact, the scene in 3-D), and the scene
posed at recorded states for any recording that draws it (tba/recording.py writes the file)."""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np

from tba import figures
from tba.sim.scene import compile_scene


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

    from tba.recording import close_recording, log_geoms, open_recording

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


def scene_poser(cfg):
    """(model, data, pose) of cfg.tool's scene for drawing recorded states in 3-D:
    pose(joints (J,), object_pos (3,), object_quat (4,)) sets them and updates the geoms."""
    model = mujoco.MjModel.from_xml_string(compile_scene(cfg.scene, cfg.tool))
    data = mujoco.MjData(model)
    adr = lambda name: int(model.joint(name).qposadr[0])  # noqa: E731
    fixed = [(adr(j.name), j.fixed) for j in cfg.scene.arm.joints if not j.moving]
    moving = [adr(j.name) for j in cfg.scene.arm.joints if j.moving]
    obj = adr("object")

    def pose(joints: np.ndarray, object_pos: np.ndarray, object_quat: np.ndarray) -> None:
        data.qpos[moving] = joints
        for a, value in fixed:
            data.qpos[a] = value
        data.qpos[obj:obj + 3] = object_pos
        data.qpos[obj + 3:obj + 7] = object_quat
        mujoco.mj_kinematics(model, data)

    mujoco.mj_forward(model, data)
    return model, data, pose
