"""A goal image a user supplies (`tba stage=generate goal_image=PATH`): read, checked, resized.

PNG/JPEG (any mode; colour is turned into luma) or .npy (uint8 0..255, or floats in [0, 1]).
It must have the camera's aspect ratio and at least its size; a larger one is area-averaged
down to it, as the camera's own frames are.
"""

from __future__ import annotations

import hashlib
from pathlib import Path

import numpy as np

from tba import artifacts, figures
from tba.config import ConfigError
from tba.evaluation import known as known_
from tba.features import extractor as fx


def load(path: str | Path, shape: tuple[int, int]) -> np.ndarray:
    """(H, W) uint8 goal image at the camera's size `shape`."""
    p = Path(path)
    if not p.is_file():
        raise ConfigError(f"goal_image={path}: no such file")
    if p.suffix == ".npy":
        try:
            raw = np.load(p, allow_pickle=False)
        except ValueError as err:
            raise ConfigError(f"goal_image={path} is not a plain .npy array ({err})") from err
        return check(raw, shape, str(path))
    from PIL import Image, UnidentifiedImageError

    try:
        with Image.open(p) as im:
            raw = np.asarray(im.convert("L"))
    except (UnidentifiedImageError, OSError) as err:
        raise ConfigError(f"goal_image={path} is not an image PIL can read ({err}); give a PNG, JPEG or .npy") from err
    return check(raw, shape, str(path))


def check(raw: np.ndarray, shape: tuple[int, int], name: str = "goal image") -> np.ndarray:
    """Validate and resize an image array (H', W') or (H', W', 3|4) to uint8 `shape`."""
    h, w = shape
    a = np.asarray(raw)
    if a.ndim == 3 and a.shape[2] in (3, 4):
        a = a[..., :3].astype(np.float64) @ [0.299, 0.587, 0.114]  # the camera's luma
    if a.ndim != 2:
        raise ConfigError(f"{name}: an image of shape {list(np.shape(raw))}; expected [height, width] grayscale "
                          f"or [height, width, 3] colour")
    if not np.issubdtype(a.dtype, np.number) or not np.all(np.isfinite(a)):
        raise ConfigError(f"{name} holds NaN or infinite values: give finite pixel values")
    if a.dtype != np.uint8:
        a = a.astype(np.float64)
        scale = 255.0 if a.max() <= 1.0 else 1.0  # floats in [0, 1], or 0..255 values
        if a.min() < 0 or a.max() * scale > 255.0 + 1e-6:
            raise ConfigError(f"{name}: pixel values in [{a.min():g}, {a.max():g}]; expected [0, 1] or 0..255")
        a = a * scale
    H, W = a.shape
    if H < h or W < w or H * w != W * h or H % h or W % w:
        raise ConfigError(f"{name} is {W}x{H} pixels (width x height); the camera's images are {w}x{h}: give "
                          f"{w}x{h} or a whole multiple of it ({2 * w}x{2 * h}, ...)")
    small = a.reshape(h, H // h, w, W // w).mean(axis=(1, 3))  # area average, as the camera's frames
    return np.clip(np.rint(small), 0, 255).astype(np.uint8)


def digest(image: np.ndarray) -> str:
    return hashlib.sha256(np.ascontiguousarray(image).tobytes()).hexdigest()[:16]


def plan_for(cfg, tr, kn: "known_.Known", image: np.ndarray, output) -> tuple[dict, dict]:
    """The paper's planner towards `image` (H, W) from the first initial pose with the object at
    its usual place (plus eval.object_offset), the motion executed; writes the motion
    (tables/planned_motion.csv) and a figure (start | goal | predicted | executed) under
    output(folder, name). Returns (arrays, metrics)."""
    from tba.evaluation.methods import paper
    from tba.model import teacher
    from tba.sim import execute, goals

    gc, ex, T = goals.goal_config(cfg, 1), tr.body.features.extractor, cfg.babble.samples
    initial = np.array(gc.babble.initial_poses[0], np.float32)
    xy = np.array(gc.scene.object.pos[:2], np.float32)
    start = execute.execute(gc, [execute.Job(initial, np.repeat(initial[None], T, 0), xy, keep=True)])[0]
    x0 = teacher.make(ex, {"images": start["images"][None], "joints": start["joints"][None],
                           "joint_range": known_.joint_range(cfg)}, np.array([0])).numpy()[:, 0]
    goal_f = fx.extract(ex, image[None])
    planned = paper.plan_goals(cfg, tr.model, kn, cfg.tool.name, x0, goal_f, start["joints"][:1])
    done = execute.execute(gc, [execute.Job(initial, planned["samples"][0], xy)])[0]
    arrays = {"samples": planned["samples"][0], "loss": planned["loss"], "start_image": start["images"][0],
              "goal_image": image, "final_image": done["final_image"], "final_px": done["final_px"],
              "start_px": start["final_px"], "prediction": planned["prediction"][0]}
    metrics = {"generate.plan_loss": float(planned["loss"][0]), "generate.rollout_steps": float(planned["steps"][0]),
               "generate.seconds": float(planned["seconds"][0]),
               "generate.executed_shift_px": float(np.linalg.norm(done["final_px"] - start["final_px"]))}
    names = [j.name for j in cfg.scene.arm.joints if j.moving]
    t_s = np.arange(T) * cfg.babble.sample_period_s
    csv = "time_s," + ",".join(names) + "\n" + "".join(
        f"{t:.2f}," + ",".join(f"{q:.5f}" for q in row) + "\n" for t, row in zip(t_s, arrays["samples"]))
    artifacts.write_text(output("tables", "planned_motion.csv"), csv)
    frames = np.stack([arrays["start_image"] / 255.0, image / 255.0,
                       fx.decode(ex, planned["prediction"][0, -1, :goal_f.shape[1]]), arrays["final_image"] / 255.0])
    figures.labelled_grid(output("figures", "goal_image_plan.png"), figures.to_uint8(frames)[None],
                          [f"tool {cfg.tool.name}"], ["start", "goal image", "predicted final", "executed final"],
                          "a plan from a goal image", zoom=6)
    return arrays, metrics
