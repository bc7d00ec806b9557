"""Every method's proposed motions executed in the simulator (tba/sim/execute.py), with the
goal's tool, start pose and object start; the outcome is the object's true final position,
projected into the image. Never a model's prediction.

A method that uses no learned model (no motion, replay, the oracle) proposes the same motions
for a goal set whatever the extractor, body or planner: its outcomes are remembered once per
goal set and motions (tba/sim/execute.py `remembered`) and every later evaluation of that goal
set reads them.
"""

from __future__ import annotations

import numpy as np

from tba.sim import execute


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
            jobs = [execute.Job(starts[i], s[r], xy[i], m.name == "plan" and a["goal"][r] < e.example_goals)
                    for i, r in enumerate(todo)]
            label, pool = f"evaluate {t}: {m.name}", lambda: pool_for(G * len(methods))
            if not m.uses_model:  # the same motions whatever the model: remembered per goal set
                final[m.name][todo], now = execute.remembered(gc, worlds[t], jobs, cfg.paths.cache, pool, label)
                simulated[m.name] += len(jobs) * now
                continue
            outs = execute.execute(gc, jobs, pool(), label=label)
            final[m.name][todo] = [o["final_px"] for o in outs]
            simulated[m.name] += len(jobs)
            if m.name == "plan":  # its final frames and example goals' outcomes, for attribution and figures
                images.update({int(r): o["final_image"] for r, o in zip(todo, outs)})
                kept.update({int(r): o for r, o in zip(todo, outs) if "images" in o})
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
