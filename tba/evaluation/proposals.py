"""Every method's proposed motions for the goal sets (docs/method.md, "Planning from a goal image"): per tool of
eval.tools its goal episodes (tba/sim/goals.py), what each method sees of a goal
(methods.Goals), and the per-goal rows the generate stage stores and evaluate executes.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Optional

import numpy as np

from tba.evaluation import known
from tba.evaluation import methods as methods_
from tba.evaluation import motions
from tba.evaluation.methods import plan as plan_method
from tba.features import readout
from tba.model import teacher
from tba.sim import babble as sim_babble
from tba.sim import goals, visibility


# the generate stage's stored motions (and the goal_image stage's)
FORMAT = "tba.generate"


@dataclass
class Generated:
    arrays: dict  # per goal row: tool, goal meta, each method's joint samples, loss, steps, seconds
    methods: list[str]
    path: Path
    cache_key: str
    cache_hit: bool
    run_id: Optional[str]
    metrics: dict
    tools: object  # the tools stage's ToolsResult
    goal_cfgs: dict  # tool -> the babbling config of its goal episodes


def goal_config(cfg, arrays: dict):
    """The babbling config that made a goal set's episodes (their count per pose)."""
    return goals.goal_config(cfg, len(arrays["joints"]) // (len(cfg.eval.initial_poses) or len(cfg.babble.initial_poses)))


def goal_batch(tc, ti: int, ex, babble: Callable, world: Callable) -> tuple[methods_.Goals, dict, np.ndarray, dict]:
    """One tool's goals (tool config tc, its place ti in eval.tools), their features from
    extractor ex, their episodes babbled by babble(config) -> arrays, the world they run in
    world(config) -> dict (tba/stages/data.py): (what methods see, the episodes' arrays, teacher
    sequences, left out)."""
    arrays, idx, left_out = goals.goal_episodes(tc, babble)
    gc = goal_config(tc, arrays)
    x = teacher.make(ex, arrays, idx).numpy()  # (B, T, io)
    F = ex.n_features
    g = methods_.Goals(tc.tool.name, ti, gc, x[:, 0], x[:, -1, :F], arrays["joints"][idx, 0],
                       sim_babble.plan(gc)[2][idx].astype(np.float32), arrays["object_px"][idx, -1], idx,
                       motions.candidate_seeds(tc.eval.goal_seed, ti, idx), arrays["joints"][idx],
                       world(gc))
    return g, arrays, x, left_out


def propose_all(cfg, tool_cfgs: dict, tr, kn: known.Known, methods: list, pool_for,
                babble: Callable, world: Callable) -> tuple[dict, dict, dict]:
    """Every method's motions for every tool's goals (tool_cfgs: tool -> its config), through
    the body and PB of the tools result tr and what the model knows, kn: (per-goal arrays,
    generate.* metrics, tool -> the babbling config of its goal episodes)."""
    ex = tr.body.features.extractor
    reader = functools.cache(lambda: readout.for_extractor(cfg, ex, tr.body.features.arrays))
    ctx = methods_.Context(cfg, tr.model, kn, plan_method.rollout_steps(cfg), pool_for, ex, reader)
    rows: dict[str, list] = {}
    metrics, gcfgs = {}, {}
    for ti, (t, tc) in enumerate(tool_cfgs.items()):
        g, arrays, x, left_out = goal_batch(tc, ti, ex, babble, world)
        gcfgs[t], idx, B = g.gc, g.episode, len(g.episode)
        row = {"tool": np.array([t] * B), "goal": np.arange(B), "episode": idx, "pose": arrays["pose_index"][idx],
               "object_xy": g.object_xy, "start_px": arrays["object_px"][idx, 0], "goal_px": g.goal_px,
               "goal_pos": arrays["object_pos"][idx, -1], "start_image": arrays["images"][idx, 0],
               "goal_image": arrays["images"][idx, -1], "goal_joints": g.goal_joints, "goal_features": g.goal_f,
               "start_frame": g.x0, "goal_teacher": x, "tool_pb": np.repeat(kn.pb[t][None], B, 0).astype(np.float32)}
        for m in methods:
            row.update({f"{m.name}.{k}": v for k, v in m.propose(ctx, g, m.name).items()})
        for k, v in row.items():
            rows.setdefault(k, []).append(np.asarray(v))
        print(f"  generate {t}: {B} goals, {len(methods)} methods (planning loss {np.mean(row['plan.loss']):.5f})",
              flush=True)
        metrics[f"generate.goals.{t}"] = float(B)
        metrics.update({f"generate.left_out.{r}.{t}": float(k) for r, k in left_out.items()})
        metrics.update({f"generate.pb.{t}.{i}": float(v) for i, v in enumerate(kn.pb[t])})  # the PB it planned with
        for m in methods:
            if np.isfinite(row[f"{m.name}.loss"]).any():
                metrics[f"generate.{m.name}_loss.{t}"] = float(np.nanmedian(row[f"{m.name}.loss"]))
        if B < cfg.eval.goals_per_tool:
            print(f"  generate: tool {t} has {B} goals of eval.goals_per_tool={cfg.eval.goals_per_tool}: too few "
                  f"episodes moved the object {cfg.eval.min_displacement_px} px in view", flush=True)
    arrays = {k: np.concatenate(v) for k, v in rows.items()}
    metrics["generate.visible_margin_px"] = visibility.margin_px(cfg)
    for m in methods:
        metrics[f"generate.{m.name}.rollout_steps_per_goal"] = float(np.mean(arrays[f"{m.name}.steps"]))
        metrics[f"generate.{m.name}.seconds_per_goal"] = float(np.nanmean(arrays[f"{m.name}.seconds"]))
    return arrays, metrics, gcfgs
