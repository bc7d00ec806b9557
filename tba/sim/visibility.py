"""Whether the camera sees the object: inside the visible area (32 x 24 px, the paper's), and
not hidden under the arm or a tool (white object, bright arm: a covered object is not in the
goal image). The simulator knows where the object is; a segmentation render tells which
of its pixels the camera sees.

A goal is scored "within R pixels of the goal position in the visible area" (the paper), so
a goal whose object ends outside the frame or covered has a goal image that does not show
where it went: no method that reads the image can aim for it (docs/method.md, "Goal sets").
"""

from __future__ import annotations

import functools

import numpy as np
from omegaconf import OmegaConf

import tba  # noqa: F401  (sets MUJOCO_GL before mujoco loads)
import mujoco

from tba.sim import physics
from tba.sim.scene import compile_scene

# why an episode is no goal, in the order checked (an episode counts under its first reason)
REASONS = ("still", "start_outside", "end_outside", "end_hidden")


def cm_per_px(cfg) -> float:
    """Desk centimetres per image pixel at the object's central start (computed once per scene
    and tool: every goal set asks)."""
    return _cm_per_px(OmegaConf.to_yaml(cfg.scene, resolve=True), OmegaConf.to_yaml(cfg.tool, resolve=True))


@functools.lru_cache(maxsize=8)
def _cm_per_px(scene_yaml: str, tool_yaml: str) -> float:
    scene = OmegaConf.create(scene_yaml)
    sim = physics.make_sim(compile_scene(scene, OmegaConf.create(tool_yaml)), scene)
    mujoco.mj_forward(sim.model, sim.data)
    return physics.cm_per_px(sim, [*scene.object.pos, 0.0])


def object_radius_px(cfg) -> float:
    """The object's radius in image pixels at its central start."""
    return 100 * cfg.scene.object.radius / cm_per_px(cfg)


def view(cfg) -> dict[str, float]:
    """How large the camera sees things: desk cm per pixel at the object's central start, and
    the tool's narrowest segment in pixels there (no such metric for the bare hand)."""
    scale = cm_per_px(cfg)
    widths = [s.width for s in cfg.tool.segments]
    return {"babble.cm_per_px": scale, **({"babble.tool_width_px": 100 * min(widths) / scale} if widths else {})}


def margin_px(cfg) -> float:
    """eval.visible_margin_px, its default (null) being the object's radius in pixels."""
    m = cfg.eval.visible_margin_px
    return object_radius_px(cfg) if m is None else float(m)


def in_frame(px: np.ndarray, width: int, height: int, margin: float) -> np.ndarray:
    """(...,) bool: the point (..., 2) (u, v) lies at least `margin` px inside the frame."""
    u, v = px[..., 0], px[..., 1]
    return (u >= margin) & (u <= width - margin) & (v >= margin) & (v <= height - margin)


def seen_fraction(cfg, arrays: dict, rows: np.ndarray, sample: int = -1) -> np.ndarray:
    """(len(rows),) the share of the object's silhouette the camera sees at `sample` of each
    episode: its pixels in a segmentation render of the recorded state over its pixels with
    every other geom hidden (0 where none of it is in the frame)."""
    sim = _segmenting_sim(OmegaConf.to_yaml(cfg.scene, resolve=True), OmegaConf.to_yaml(cfg.tool, resolve=True))
    m, d, obj = sim.model, sim.data, sim.object_geom
    groups = m.geom_group.copy()
    option = mujoco.MjvOption()
    alone_groups = np.full_like(groups, 5)  # group 5 is hidden under the default option
    alone_groups[obj] = groups[obj]

    def count() -> int:
        sim.renderer.update_scene(d, camera=sim.camera, scene_option=option)
        seg = sim.renderer.render()  # (H*s, W*s, 2): object id, object type
        return int(np.sum((seg[..., 0] == obj) & (seg[..., 1] == mujoco.mjtObj.mjOBJ_GEOM)))

    out = np.zeros(len(rows))
    for i, r in enumerate(rows):
        d.qpos[sim.moving_qpos] = arrays["joints"][r, sample]
        d.qpos[sim.fixed_qpos] = sim.fixed_value
        d.qpos[sim.object_qpos:sim.object_qpos + 3] = arrays["object_pos"][r, sample]
        d.qpos[sim.object_qpos + 3:sim.object_qpos + 7] = arrays["object_quat"][r, sample]
        mujoco.mj_forward(m, d)  # kinematics alone leaves the camera and lights where they were
        seen = count()
        m.geom_group[:] = alone_groups
        alone = count()
        m.geom_group[:] = groups
        out[i] = seen / alone if alone else 0.0
    return out


@functools.lru_cache(maxsize=8)
def _segmenting_sim(scene_yaml: str, tool_yaml: str) -> physics.Sim:
    """A scene whose renderer draws object ids (one per scene and tool: every goal set asks)."""
    scene = OmegaConf.create(scene_yaml)
    sim = physics.make_sim(compile_scene(scene, OmegaConf.create(tool_yaml)), scene)
    sim.renderer.enable_segmentation_rendering()
    return sim


def reasons(cfg, arrays: dict, min_px: float) -> dict[str, np.ndarray]:
    """{reason: (N,) bool} for the episodes of `arrays` babbled with `cfg`: the object moved
    less than `min_px`, started or ended outside the frame by eval.visible_margin_px, or ended
    with less than eval.min_seen_fraction of it seen. A negative margin checks movement only
    (every goal kept, in view or not)."""
    px, cam = arrays["object_px"], cfg.scene.camera
    moved = np.linalg.norm(px[:, -1] - px[:, 0], axis=-1) >= min_px
    out = {r: np.zeros(len(px), bool) for r in REASONS}
    out["still"] = ~moved
    margin = margin_px(cfg)
    if margin < 0:
        return out
    out["start_outside"] = ~in_frame(px[:, 0], cam.width, cam.height, margin)
    out["end_outside"] = ~in_frame(px[:, -1], cam.width, cam.height, margin)
    ask = np.flatnonzero(moved & ~out["start_outside"] & ~out["end_outside"])  # render only where it matters
    if cfg.eval.min_seen_fraction > 0 and len(ask):
        out["end_hidden"][ask] = seen_fraction(cfg, arrays, ask) < cfg.eval.min_seen_fraction
    return out
