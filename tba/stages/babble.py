"""Stage `babble`: body babbling with one tool -> a cached data set (DESIGN.md section 4).

`run(cfg)` simulates, or finds in the cache, the data set of cfg.tool and logs one MLflow
run: the flattened config, the metrics of the data set, a PNG contact sheet and a Rerun
recording. Later stages call it for each tool they need.
"""

from __future__ import annotations

import json
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Optional

import numpy as np
from omegaconf import OmegaConf

from tba import artifacts, cache, figures, tracking
from tba.config import to_container
from tba.sim import babble as sim_babble
from tba.sim import dataset, physics
from tba.sim.scene import compile_scene

STAGE = "babble"
NOT_IN_KEY = ("workers", "chunk", "select")  # babble settings that cannot change the simulated data


@dataclass
class BabbleResult:
    path: Path  # the data set file
    arrays: dict[str, np.ndarray]
    meta: dict
    cache_key: str
    cache_hit: bool
    run_id: str


def cache_payload(cfg) -> dict:
    babble = {k: v for k, v in to_container(cfg.babble).items() if k not in NOT_IN_KEY}
    return {"seed": cfg.seed, "scene": to_container(cfg.scene), "tool": to_container(cfg.tool), "babble": babble}


def cache_key(cfg) -> str:
    return cache.key(STAGE, dataset.VERSION, cache_payload(cfg))


def validate(cfg) -> None:
    """Every check that can fail on the config alone, before any simulation."""
    sim_babble.plan(cfg)
    compile_scene(cfg.scene, cfg.tool)
    physics.timing(cfg.babble, cfg.scene)
    sim_babble.worker_count(cfg.babble)


def summarize(arrays: dict[str, np.ndarray]) -> dict[str, float]:
    """The data set's metrics, named as MLflow logs them (a function of the data alone)."""
    n, t = arrays["joints"].shape[:2]
    touched = arrays["contact"].any(axis=1)  # (N,)
    px = arrays["object_px"]
    shift = np.linalg.norm(px[:, -1] - px[:, 0], axis=-1)  # (N,) final displacement in pixels
    moved = shift >= 1.0
    m = {
        "babble.sequences": n,
        "babble.frames": n * t,
        "babble.contact_fraction": touched.mean(),
        "babble.moved_fraction": moved.mean(),
        "babble.median_displacement_px": float(np.median(shift)),
        "babble.off_desk_fraction": (arrays["object_pos"][:, -1, 2] < 0).mean(),
        "babble.max_tracking_error_rad": float(np.abs(arrays["joints"] - arrays["targets"]).max()),
    }
    for p in np.unique(arrays["pose_index"]):
        sel = arrays["pose_index"] == p
        m[f"babble.contact_fraction.pose{p}"] = touched[sel].mean()
        m[f"babble.moved_fraction.pose{p}"] = moved[sel].mean()
    return {k: float(v) for k, v in m.items()}


def progress_printer(label: str, stream=sys.stderr):
    start = time.perf_counter()
    last = [-1.0]

    def report(done: int, total: int) -> None:
        now = time.perf_counter() - start
        if done < total and now - last[0] < 2.0:  # a line every 2 s at most
            return
        last[0] = now
        eta = now / done * (total - done) if done else float("nan")
        print(f"  {label}: {done}/{total} sequences ({100 * done // total}%), {now:.1f} s, eta {eta:.0f} s",
              file=stream, flush=True)

    return report


def contact_sheet(arrays: dict[str, np.ndarray], rows: int, cols: int = 6, zoom: int = 4) -> np.ndarray:
    """A grid of frames (uint8): evenly spaced sequences down, evenly spaced samples across."""
    images = arrays["images"]
    n, t = images.shape[:2]
    seqs = np.unique(np.linspace(0, n - 1, min(rows, n)).round().astype(int))
    steps = np.unique(np.linspace(0, t - 1, min(cols, t)).round().astype(int))
    return figures.grid(images[seqs][:, steps], zoom)


def record(path: Path, cfg, arrays: dict[str, np.ndarray], meta: dict, run_id: str) -> Path:
    """Rerun recording of a few sequences: camera frames with the object's pixel, joint
    angles against their set-points, contact, and the arm, tool and object in 3-D."""
    import mujoco
    import rerun as rr

    from tba.recording import close_recording, log_geoms, open_recording

    model = mujoco.MjModel.from_xml_string(compile_scene(cfg.scene, cfg.tool))
    data = mujoco.MjData(model)
    sim_fixed = [(int(model.joint(j.name).qposadr[0]), j.fixed) for j in cfg.scene.arm.joints if not j.moving]
    moving = [int(model.joint(j.name).qposadr[0]) for j in cfg.scene.arm.joints if j.moving]
    obj = int(model.joint("object").qposadr[0])
    names = meta["joint_names"]
    n, t = arrays["joints"].shape[:2]
    seqs = np.unique(np.linspace(0, n - 1, min(cfg.tracking.record_sequences, n)).round().astype(int))

    rec = open_recording(path, run_id, f"babble {cfg.tool.name}")
    try:
        mujoco.mj_forward(model, data)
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
                data.qpos[moving] = arrays["joints"][i, k]
                for adr, value in sim_fixed:
                    data.qpos[adr] = value
                data.qpos[obj:obj + 3] = arrays["object_pos"][i, k]
                data.qpos[obj + 3:obj + 7] = arrays["object_quat"][i, k]
                mujoco.mj_kinematics(model, data)
                log_geoms(rec, model, data)
                rec.log("scene/object_path", rr.LineStrips3D([arrays["object_pos"][i, :k + 1]], radii=0.003))
    finally:
        close_recording(rec)
    return path


def _simulate_into_cache(cfg, entry: Path, key: str, pool) -> tuple[dict, dict, dict]:
    artifacts.remove_stale_temporaries(entry)
    data = sim_babble.simulate(cfg, pool=pool, progress=progress_printer(f"babble {cfg.tool.name}"))
    seconds = float(data.pop("seconds"))
    n, t = data["joints"].shape[:2]
    timing = {"babble.seconds": seconds, "babble.frames_per_s": n * t / seconds,
              "babble.workers": float(sim_babble.worker_count(cfg.babble))}
    moving = [j for j in cfg.scene.arm.joints if j.moving]
    data["joint_range"] = np.array([list(j.range) for j in moving], np.float32)
    meta = {
        "tool": cfg.tool.name,
        "joint_names": [j.name for j in moving],
        "sample_period_s": cfg.babble.sample_period_s,
        "cache_key": key,
        # what determines the data, not where it was written or how fast: the same
        # config and seed give the same bytes
        "config": cache_payload(cfg),
        "summary": summarize(data),
    }
    # the side files first, the data set last: the entry is complete once dataset.npz exists
    artifacts.write_text(entry / "config.yaml", OmegaConf.to_yaml(cfg, resolve=True))
    artifacts.write_text(entry / "timing.json", json.dumps(timing, indent=1))
    dataset.save(entry / "dataset.npz", data, meta)
    return data, meta, timing


def _read_timing(entry: Path) -> dict:
    """How fast the cached data set was made (absent if its timing file was removed)."""
    try:
        return json.loads((entry / "timing.json").read_text())
    except (OSError, ValueError):
        return {}


def run(cfg, pool=None, quiet: bool = False, parent: Optional[str] = None) -> BabbleResult:
    validate(cfg)
    key = cache_key(cfg)
    entry = cache.entry(cfg.paths.cache, STAGE, key)
    path = entry / "dataset.npz"
    with tracking.stage_run(cfg, STAGE, key, tool=cfg.tool.name, parent=parent) as sr:
        hit = path.exists()
        if hit:
            arrays, meta = dataset.load(path)
            timing = _read_timing(entry)
        else:
            arrays, meta, timing = _simulate_into_cache(cfg, entry, key, pool)
        summary = {**meta["summary"], **timing}
        sr.client.set_tag(sr.run_id, "tba.cache_hit", str(hit).lower())
        sr.client.set_tag(sr.run_id, "tba.dataset", str(path))
        tracking.log_metrics(sr, summary)
        tool = cfg.tool.name
        sheet = figures.save_png(sr.files / f"contact_sheet_{tool}.png",
                         contact_sheet(arrays, cfg.tracking.contact_sheet_sequences))
        tracking.log_artifact(sr, sheet, "figures")
        rrd = record(sr.files / f"babble_{tool}.rrd", cfg, arrays, meta, sr.run_id)
        tracking.log_artifact(sr, rrd, "recordings")
        tracking.log_artifact(sr, entry / "config.yaml", "dataset")
    if not quiet:
        s = summary
        print(f"babble {tool}: {int(s['babble.sequences'])} sequences, {int(s['babble.frames'])} frames"
              f"{' (cache hit)' if hit else ''}; made at {s.get('babble.frames_per_s', float('nan')):.0f} frames/s; "
              f"contact {100 * s['babble.contact_fraction']:.0f} %, moved >= 1 px "
              f"{100 * s['babble.moved_fraction']:.0f} %")
        print(f"  data set   {path}")
        print(f"  MLflow     {tracking.describe(sr)}")
        print(f"  recording  {rrd}  (view: rerun {rrd}; also an MLflow artifact)")
        print(f"  figure     {sheet}")
    return BabbleResult(path, arrays, meta, key, hit, sr.run_id)
