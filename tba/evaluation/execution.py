"""Every method's proposed motions executed in the simulator (tba/sim/execute.py), with the
goal's tool, start pose and object start; the outcome is the object's true final position,
projected into the image. Never a model's prediction.

A method that uses no learned model (no motion, replay, the oracle) proposes the same motions
for a goal set whatever the extractor, body or planner: its outcomes are stored once per goal
set and motions (cache/executed/KEY/) and every later evaluation of that goal set reads them.
"""

from __future__ import annotations

import hashlib

import numpy as np

from tba import artifacts, cache
from tba.sim import execute

STAGE = "executed"
VERSION = 1


def key(world: dict, starts: np.ndarray, samples: np.ndarray, xy: np.ndarray) -> str:
    """The outcome of these motions depends on them and on the world they run in alone."""
    motions = hashlib.sha256(b"".join(np.ascontiguousarray(x, np.float32).tobytes()
                                      for x in (starts, samples, xy))).hexdigest()[:20]
    return cache.key(STAGE, VERSION, {"motions": motions, "world": world}, code=[__name__])


def execute_methods(cfg, gen, methods: list, pool_for, worlds: dict) -> tuple[dict, dict, dict]:
    """(final px per method {name: (G, 2)}, NaN where a method made no attempt; the planner's
    final frames {row: (H, W)} and full outcomes of its example goals {row: arrays}; episodes
    simulated per method in this call). pool_for(jobs) gives the simulator's worker pool;
    worlds[tool] what each tool's goals run in (the babble stage's key payload)."""
    a, e = gen.arrays, cfg.eval
    G = len(a["tool"])
    final = {m.name: np.full((G, 2), np.nan, np.float32) for m in methods}
    images, kept, simulated = {}, {}, {m.name: 0 for m in methods}
    for t in cfg.eval.tools:
        gc = gen.goal_cfgs[t]
        rows = np.flatnonzero(a["tool"] == t)
        for m in methods:
            s = a[f"{m.name}.samples"]
            todo = rows[np.isfinite(s[rows]).all((1, 2))]
            if not len(todo):
                continue
            starts, xy = a["goal_joints"][todo, 0], a["object_xy"][todo]
            shared = None if m.uses_model else key(worlds[t], starts, s[todo], xy)
            entry = None if shared is None else cache.entry(cfg.paths.cache, STAGE, shared)
            if entry is not None and (entry / "final.npz").exists():
                final[m.name][todo] = artifacts.load_arrays(entry / "final.npz", "executed outcomes")[0]["final_px"]
                continue
            jobs = [execute.Job(starts[i], s[r], xy[i], m.name == "plan" and a["goal"][r] < e.example_goals)
                    for i, r in enumerate(todo)]
            outs = execute.execute(gc, jobs, pool_for(G * len(methods)), label=f"evaluate {t}: {m.name}")
            simulated[m.name] += len(jobs)
            final[m.name][todo] = [o["final_px"] for o in outs]
            if m.name == "plan":
                images.update({int(r): o["final_image"] for r, o in zip(todo, outs)})
                kept.update({int(r): o for r, o in zip(todo, outs) if "images" in o})
            if entry is not None:
                with cache.lock(entry):
                    artifacts.save_arrays(entry / "final.npz", {"final_px": final[m.name][todo]}, {"tool": t})
    return final, {"images": images, "kept": kept}, simulated


def frames(gen, rows: list[int], names: list[str], pool_for) -> dict[str, np.ndarray]:
    """{method: (len(rows), T, H, W) uint8}: the camera frames of each named method's motion for
    these goal rows, executed again with every frame kept (for figures; a few episodes)."""
    a = gen.arrays
    out = {n: [None] * len(rows) for n in names}
    for t in dict.fromkeys(a["tool"][rows]):
        mine = [i for i, r in enumerate(rows) if a["tool"][r] == t]
        for n in names:
            jobs = [execute.Job(a["goal_joints"][rows[i], 0], a[f"{n}.samples"][rows[i]], a["object_xy"][rows[i]], True)
                    for i in mine]
            for i, o in zip(mine, execute.execute(gen.goal_cfgs[t], jobs, pool_for(len(jobs)), label=f"frames {t}: {n}")):
                out[n][i] = o["images"]
    return {n: np.stack(v) for n, v in out.items()}
