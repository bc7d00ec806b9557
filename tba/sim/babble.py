"""Body babbling: random smooth arm motions over the desk, recorded as joints and images.

Each sequence starts at one of the configured initial poses (left and right of the
object) and visits babble.random_poses random poses along quintic legs. Sequence i of
initial pose p draws its poses from its own generator seeded by (seed, p, i), and the
simulation restarts from a reset state for every sequence, so a sequence's data depend
on nothing but the config: the result is the same in one process or many, in any order.
The tool does not enter the seed: the same seed moves the arm the same way with every
tool, so differences between tools' data sets come from the tools.
"""

from __future__ import annotations

import time
from concurrent.futures import ProcessPoolExecutor
from typing import Callable, Optional

import numpy as np

from tba.config import ConfigError
from tba.sim import physics
from tba.sim.pool import make_pool, worker_count
from tba.sim.scene import compile_scene
from tba.sim.trajectory import waypoints

Progress = Callable[[int, int], None]  # (sequences done, sequences total)


def plan(cfg) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Every sequence's waypoints (N, random_poses + 1, J), initial-pose index (N,) and object
    start (N, 2): uniform in scene.object.pos +- babble.object_spread, drawn after the poses
    from the sequence's own generator (so the same seed also starts the object at the same
    place with every tool)."""
    b = cfg.babble
    moving = [j for j in cfg.scene.arm.joints if j.moving]
    J = len(moving)
    for key in ("pose_low", "pose_high"):
        if len(b[key]) != J:
            raise ConfigError(f"babble.{key} has {len(b[key])} values; the scene has {J} moving joints")
    low, high = np.array(b.pose_low, float), np.array(b.pose_high, float)
    if not np.all(low < high):
        raise ConfigError("babble.pose_low must be below babble.pose_high for every moving joint")
    for j, lo, hi in zip(moving, low, high):
        if lo < j.range[0] or hi > j.range[1]:
            raise ConfigError(f"babble pose range [{lo}, {hi}] of {j.name} leaves its joint range {list(j.range)}")
    if b.sequences_per_pose < 1 or b.samples < 2 or b.random_poses < 1:
        raise ConfigError("babble.sequences_per_pose and babble.random_poses must be >= 1, babble.samples >= 2")
    if len(b.object_spread) != 2:
        raise ConfigError(f"babble.object_spread needs (dx, dy) half-widths in metres, got {list(b.object_spread)}")
    centre, spread = np.array(cfg.scene.object.pos, float), np.array(b.object_spread, float)
    points, pose_index, starts = [], [], []
    for p, initial in enumerate(b.initial_poses):
        if len(initial) != J:
            raise ConfigError(f"babble.initial_poses[{p}] has {len(initial)} values; the scene has {J} moving joints")
        for i in range(b.sequences_per_pose):
            # the tools' motions keep the original seeding; the body's own set draws other ones
            rng = np.random.default_rng([cfg.seed, p, i] + ([1] if b.motions == "body" else []))
            points.append(waypoints(np.array(initial, float), low, high, b.random_poses, rng))
            starts.append(centre + rng.uniform(-spread, spread))
            pose_index.append(p)
    return np.stack(points), np.array(pose_index, np.int16), np.stack(starts)


# One simulator per scene and worker process, built on first use: building the renderer
# (an EGL context) costs more than a sequence.
_WORKER_SIMS: dict[str, physics.Sim] = {}


def _simulate_chunk(xml: str, scene, babble, items: list[tuple[int, np.ndarray, np.ndarray]]):
    key = physics.sim_key(xml)
    if key not in _WORKER_SIMS:
        _WORKER_SIMS[key] = physics.make_sim(xml, scene)
    sim = _WORKER_SIMS[key]
    return [(i, physics.run_sequence(sim, pts, babble, scene, xy)) for i, pts, xy in items]


def simulate(cfg, pool: Optional[ProcessPoolExecutor] = None,
             progress: Optional[Progress] = None) -> dict[str, np.ndarray]:
    """Babble with cfg.tool in cfg.scene; arrays indexed [sequence, sample, ...].

    Uses `pool` when given (callers that babble several tools share one), otherwise
    babble.workers processes, or this process alone when that is 1.
    """
    from omegaconf import OmegaConf

    points, pose_index, starts = plan(cfg)
    xml = compile_scene(cfg.scene, cfg.tool)
    physics.timing(cfg.babble, cfg.scene)  # fail on bad timing before starting workers
    # plain containers travel to spawned workers without OmegaConf's node machinery
    scene = OmegaConf.create(OmegaConf.to_container(cfg.scene, resolve=True))
    babble = OmegaConf.create(OmegaConf.to_container(cfg.babble, resolve=True))
    n, chunk = len(points), max(1, cfg.babble.chunk)
    items = [(i, points[i], starts[i]) for i in range(n)]
    chunks = [items[s:s + chunk] for s in range(0, n, chunk)]
    results: dict[int, dict] = {}
    start = time.perf_counter()
    own_pool = None
    workers = worker_count(cfg.babble)
    if pool is None and workers > 1:
        pool = own_pool = make_pool(min(workers, len(chunks)))
    try:
        if pool is None:
            for c in chunks:
                results.update(_simulate_chunk(xml, scene, babble, c))
                if progress:
                    progress(len(results), n)
        else:
            futures = [pool.submit(_simulate_chunk, xml, scene, babble, c) for c in chunks]
            for fut in futures:
                results.update(fut.result())
                if progress:
                    progress(len(results), n)
    finally:
        if own_pool is not None:
            own_pool.shutdown(cancel_futures=True)
    seconds = time.perf_counter() - start
    data = {k: np.stack([results[i][k] for i in range(n)]) for k in results[0]}
    data["waypoints"] = points.astype(np.float32)
    data["pose_index"] = pose_index
    data["tool_segments"] = np.int16(len(cfg.tool.segments))  # which contact_parts bits exist
    data["seconds"] = np.float64(seconds)
    return data
