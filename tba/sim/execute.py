"""Executing motions in the simulator: joint samples -> servo set-points -> the outcome.

A motion is T joint samples (radians) every babble.sample_period_s from a start pose, as the
planner outputs them; `physics.sample_setpoints` interpolates them (PCHIP) to one set-point
per control update and `physics.run_setpoints` steps them, the loop babbling uses too. The
outcome is read from the simulator: the object's true final position, projected into the
image. Jobs run in babbling's spawned worker processes, one simulator per scene and worker.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass
from pathlib import Path
from typing import Optional

import numpy as np

from tba import artifacts, cache
from tba.sim import pool as sim_pool
from tba.sim import physics
from tba.sim.scene import compile_scene


@dataclass
class Job:
    initial: np.ndarray  # (J,) start pose (rad)
    samples: np.ndarray  # (T, J) joint samples (rad); samples[0] is replaced by `initial`
    object_xy: np.ndarray  # (2,) object start on the desk (m)
    keep: bool = False  # return every sample's arrays (images, joints, object), not only the outcome
    final_image: bool = True  # render the last frame (an outcome alone needs none: the oracle's candidates)
    until: Optional[int] = None  # stop at this sample: the outcome and arrays are of the prefix up to it


_WORKER_SIMS: dict[str, physics.Sim] = {}


def _run(xml: str, scene, babble, jobs: list[Job]) -> list[dict]:
    key = physics.sim_key(xml)
    if key not in _WORKER_SIMS:
        _WORKER_SIMS[key] = physics.make_sim(xml, scene)
    sim = _WORKER_SIMS[key]
    out = []
    for j in jobs:
        samples = np.array(j.samples, float)
        samples[0] = j.initial  # the arm starts at rest there: no jump to a first set-point
        render = "all" if j.keep else "last" if j.final_image else "none"
        r = physics.run_setpoints(sim, np.asarray(j.initial, float), physics.sample_setpoints(samples, babble, scene),
                                  babble, scene, j.object_xy, render, j.until)
        summary = {"final_px": r["object_px"][-1], "start_px": r["object_px"][0], "final_pos": r["object_pos"][-1],
                   "joints": r["joints"]}
        if render != "none":
            summary["final_image"] = r["images"][-1] if render == "all" else r["final_image"]
        out.append({**r, **summary} if j.keep else summary)
    return out


def execute(cfg, jobs: list[Job], pool=None, label: str = "") -> list[dict]:
    """Run `jobs` with cfg.tool in cfg.scene; per job {final_px (2,), start_px, final_pos (3,),
    final_image (H, W) unless the job asks for none, joints (T, J)} and, for kept jobs,
    physics.run_setpoints' arrays.
    With a `label`, progress is shown as episodes finish (tba/progress.py)."""
    from omegaconf import OmegaConf

    from tba import progress

    if not jobs:
        return []
    xml = compile_scene(cfg.scene, cfg.tool)
    scene = OmegaConf.create(OmegaConf.to_container(cfg.scene, resolve=True))
    babble = OmegaConf.create(OmegaConf.to_container(cfg.babble, resolve=True))
    chunk = max(1, cfg.babble.chunk)
    chunks = [jobs[s:s + chunk] for s in range(0, len(jobs), chunk)]
    bar = progress.bar(len(jobs), label, unit="episode") if label else None
    out = []
    for c in chunks if pool is None else [pool.submit(_run, xml, scene, babble, c) for c in chunks]:
        done = _run(xml, scene, babble, c) if pool is None else c.result()
        out += done
        if bar is not None:
            bar.update(len(done))
    if bar is not None:
        bar.close()
    return out


STAGE, VERSION = "executed", 1  # the remembered outcomes' cache folder (cache/executed/KEY/)


def outcome_key(world: dict, starts: np.ndarray, samples: np.ndarray, xy: np.ndarray) -> str:
    """The outcome of these motions (start poses (B, J), samples (B, T, J), object starts (B, 2))
    depends on them and on the world they run in alone."""
    motions = hashlib.sha256(b"".join(np.ascontiguousarray(x, np.float32).tobytes()
                                      for x in (starts, samples, xy))).hexdigest()[:20]
    return cache.key(STAGE, VERSION, {"motions": motions, "world": world}, code=[__name__])


def remembered(cfg, world: dict, jobs: list[Job], root: str, pool_for=lambda: None,
               label: str = "") -> tuple[np.ndarray, bool]:
    """((len(jobs), 2) final px of `jobs`, whether they were simulated now): the outcomes stored
    under the cache `root` when these motions ran in this world before, else executed (as
    `execute`, in the pool pool_for() gives: none is made for a remembered outcome) and stored.
    For motions that no learned model chose (no motion, a replayed motion, the oracle's): they
    are the same whichever extractor or body evaluates them."""
    entry = cache.entry(root, STAGE, outcome_key(world, np.array([j.initial for j in jobs]),
                                                 np.array([j.samples for j in jobs]), np.array([j.object_xy for j in jobs])))
    path = Path(entry) / "final.npz"
    if path.exists():
        return artifacts.load_arrays(path, "executed outcomes")[0]["final_px"], False
    final = np.array([o["final_px"] for o in execute(cfg, jobs, pool_for(), label)], np.float32)
    with cache.lock(entry):
        artifacts.save_arrays(path, {"final_px": final}, {"tool": cfg.tool.name})
    return final, True


def pool_on_demand(cfg):
    """pool_for(jobs): the simulator's worker pool for about `jobs` episodes (sim/pool.on_demand)."""
    return sim_pool.on_demand(cfg.babble)
