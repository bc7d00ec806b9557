"""Rerun recordings: one `.rrd` file per run, written without a viewer.

Open one with `rerun FILE.rrd` (rerun-sdk is pinned: a recording loads in the same and
the next Rerun version).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

import tba  # noqa: F401
import mujoco
import rerun as rr


def open_recording(path: str | Path, recording_id: str, name: str) -> rr.RecordingStream:
    rec = rr.RecordingStream("tba", recording_id=recording_id)
    rec.save(str(path))
    rec.send_recording_name(name)
    return rec


def close_recording(rec: rr.RecordingStream) -> None:
    rec.flush()
    rec.disconnect()


def _quat_xyzw(xmat: np.ndarray) -> np.ndarray:
    q = np.empty(4)
    mujoco.mju_mat2Quat(q, xmat)  # (w, x, y, z)
    return q[[1, 2, 3, 0]]


def _color(rgba: np.ndarray) -> np.ndarray:
    return (np.clip(rgba, 0, 1) * 255).astype(np.uint8)


def log_geoms(rec: rr.RecordingStream, model: mujoco.MjModel, data: mujoco.MjData, root: str = "scene",
              static: bool = False) -> None:
    """Log the boxes, capsules, cylinders and spheres of the model at their current poses.

    With static=True only geoms welded to the world are logged (once, as static data);
    otherwise only the moving ones (every frame).
    """
    for g in range(model.ngeom):
        welded = model.body_weldid[model.geom_bodyid[g]] == 0
        if welded != static:
            continue
        kind = model.geom_type[g]
        name = model.geom(g).name or f"geom_{g}"
        pos, size = data.geom_xpos[g], model.geom_size[g]
        quat = rr.Quaternion(xyzw=_quat_xyzw(data.geom_xmat[g]))
        color = _color(model.geom_rgba[g])
        if kind == mujoco.mjtGeom.mjGEOM_BOX:
            arch = rr.Boxes3D(centers=[pos], half_sizes=[size], quaternions=[quat], colors=[color],
                              fill_mode="solid")
        elif kind == mujoco.mjtGeom.mjGEOM_CAPSULE:
            axis = data.geom_xmat[g].reshape(3, 3)[:, 2]
            # Rerun's capsule starts at its translation; MuJoCo's is centred on the geom
            arch = rr.Capsules3D(lengths=[2 * size[1]], radii=[size[0]], translations=[pos - axis * size[1]],
                                 quaternions=[quat], colors=[color])
        elif kind == mujoco.mjtGeom.mjGEOM_CYLINDER:
            arch = rr.Cylinders3D(lengths=[2 * size[1]], radii=[size[0]], centers=[pos], quaternions=[quat],
                                  colors=[color], fill_mode="solid")
        elif kind == mujoco.mjtGeom.mjGEOM_SPHERE:
            arch = rr.Ellipsoids3D(centers=[pos], half_sizes=[[size[0]] * 3], colors=[color], fill_mode="solid")
        else:
            continue  # planes: the floor is context, not content
        rec.log(f"{root}/{name}", arch, static=static)


def entity_rows(path: str | Path) -> dict[str, int]:
    """{entity path: rows logged} of an .rrd file, read back with Rerun (checks, tests)."""
    from rerun.chunk import RrdReader

    rows: dict[str, int] = {}
    for chunk in RrdReader(str(path)).stream():
        rows[str(chunk.entity_path)] = rows.get(str(chunk.entity_path), 0) + chunk.num_rows
    return rows
