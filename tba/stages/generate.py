"""Stage `generate`: motions from goal images (docs/method.md, "Generation").

For every tool of eval.tools, a goal set (tba/sim/goals.py: episodes babbled with
eval.goal_seed whose object moved) and, per goal, the motion each method of eval.methods
proposes (tba/evaluation/methods/: the planner, random shooting, the nearest training motion,
the simulator oracle, the goal's own motion, no motion). The evaluate stage executes them.

With `goal_image=PATH` it plans one motion for a goal image the user supplies instead, from
the tool's first initial pose, and writes it (tables/planned_motion.csv).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from pathlib import Path
from typing import Optional

import numpy as np

from tba import artifacts, cache, tracking
from tba.artifacts import load_arrays
from tba.config import keyed, select
from tba.evaluation import goal_image as goal_image_io
from tba.evaluation import known as known_
from tba.evaluation import methods as methods_
from tba.evaluation import motions
from tba.evaluation.methods import plan as plan_method
from tba.features import readout
from tba.model import pb_phases, teacher
from tba.sim import babble as sim_babble
from tba.sim import execute, goals, visibility
from tba.stages import babble as babble_stage
from tba.stages import data as datasets
from tba.stages import graph, runner
from tba.stages import tools as tools_stage
from tba.validate import validate

STAGE = "generate"
VERSION = 2
FORMAT = "tba.generate"
KEY = keyed(STAGE)  # the settings declared key="generate" in tba/config.py


@dataclass
class Generated:
    arrays: dict  # per goal row: tool, goal meta, each method's joint samples, loss, steps, seconds
    methods: list[str]
    path: Path
    cache_key: str
    cache_hit: bool
    run_id: Optional[str]
    metrics: dict
    tools: "tools_stage.ToolsResult"
    goal_cfgs: dict  # tool -> the babbling config of its goal episodes


def tool_cfgs(cfg) -> dict:
    return {t: datasets.tool_cfg(cfg, t, "eval.tools") for t in cfg.eval.tools}  # shared: copy to change


def goal_cfg(cfg, arrays: dict):
    """The babbling config that made a goal set's episodes (their count per pose)."""
    return goals.goal_config(cfg, len(arrays["joints"]) // (len(cfg.eval.initial_poses) or len(cfg.babble.initial_poses)))


def cache_key(cfg) -> str:
    def compute():
        data = [(t, babble_stage.cache_key(goals.goal_config(c, 1))) for t, c in tool_cfgs(cfg).items()]
        code = [__name__, *(methods_.source_module(m) for m in methods_.selected(cfg))]
        return cache.key(STAGE, VERSION, select(cfg, KEY), [("tools", tools_stage.cache_key(cfg))] + data, code)

    return graph.memo(STAGE, cfg, compute)


def known(cfg, tr: "tools_stage.ToolsResult", parent: Optional[str], names: list[str]) -> known_.Known:
    """What the model knows; tools the tools stage never saw (a user's own YAML tool) get
    their PB recognised, like an unseen tool's, on their babbling with the training seed, each
    sequence at its motion's Cs(0) on the trained tools."""
    new = [t for t in names if t not in set(tr.tool)]
    data = datasets.load_data(cfg, new, parent, "eval.tools") if new else {}
    recognised = {t: pb_phases.new_tool_pb(cfg, tr.model, tr.body.features.extractor, data[t].arrays, t, tr.seq,
                                           tr.cs0, tr.role) for t in new}
    return known_.known(tr, cfg.plan.prior, recognised, {t: data[t].arrays for t in new})


def _goals(tc, ti: int, tr, parent: Optional[str]) -> tuple[methods_.Goals, dict, np.ndarray, dict]:
    """One tool's goals: (what methods see, the episodes' arrays, teacher sequences, left out)."""
    arrays, idx, left_out = goals.goal_episodes(tc, lambda c: babble_stage.run(c, quiet=True, parent=parent).arrays)
    gc = goal_cfg(tc, arrays)
    x = teacher.make(tr.body.features.extractor, arrays, idx).numpy()  # (B, T, io)
    F = tr.body.features.extractor.n_features
    g = methods_.Goals(tc.tool.name, ti, gc, x[:, 0], x[:, -1, :F], arrays["joints"][idx, 0],
                       sim_babble.plan(gc)[2][idx].astype(np.float32), arrays["object_px"][idx, -1], idx,
                       motions.candidate_seeds(tc.eval.goal_seed, ti, idx), arrays["joints"][idx],
                       babble_stage.cache_payload(gc))
    return g, arrays, x, left_out


def _generate(cfg, tr, kn: known_.Known, methods: list, pool_for, parent: Optional[str]) -> tuple[dict, dict, dict]:
    readout = functools.cache(lambda: readout.for_extractor(cfg, tr.body.features.extractor, tr.body.features.arrays))
    ctx = methods_.Context(cfg, tr.model, kn, plan_method.rollout_steps(cfg), pool_for, tr.body.features.extractor,
                           readout)
    rows: dict[str, list] = {}
    metrics, gcfgs = {}, {}
    for ti, (t, tc) in enumerate(tool_cfgs(cfg).items()):
        g, arrays, x, left_out = _goals(tc, ti, tr, parent)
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


@graph.invocation
def run(cfg, quiet: bool = False, parent: Optional[str] = None) -> Generated:
    validate(cfg)
    if cfg.goal_image:
        return run_goal_image(cfg, quiet, parent)
    methods = methods_.selected(cfg)
    key = cache_key(cfg)
    with runner.begin(cfg, STAGE, key, "generated.npz", run_name="generate", parent=parent) as st:
        pid = st.run.run_id
        tr = tools_stage.run(cfg, quiet=True, parent=pid)
        if st.hit:
            arrays, meta = load_arrays(st.main, what="generated motions")
            gcfgs = {t: goals.goal_config(tc, int(meta["per_pose"][t])) for t, tc in tool_cfgs(cfg).items()}
        else:
            with execute.pool_on_demand(cfg) as pool_for:
                kn = known(cfg, tr, pid, list(cfg.eval.tools))
                arrays, metrics, gcfgs = _generate(cfg, tr, kn, methods, pool_for, pid)
            st.save_metrics(metrics)
            meta = {"format": FORMAT, "version": VERSION, "cache_key": key, "methods": [m.name for m in methods],
                    "per_pose": {t: int(gc.babble.sequences_per_pose) for t, gc in gcfgs.items()}}
            artifacts.save_arrays(st.main, arrays, meta)
        st.publish()
    result = Generated(arrays, list(meta["methods"]), st.main, key, st.hit, st.run.run_id, st.metrics, tr, gcfgs)
    if not quiet:
        m = st.metrics
        lines = [f"  {t:<5} {int(m[f'generate.goals.{t}'])} goals, planning loss {m[f'generate.plan_loss.{t}']:.5f}"
                 + (f" (nearest training motion {m[f'generate.nearest_loss.{t}']:.5f})"
                    if f"generate.nearest_loss.{t}" in m else "") for t in cfg.eval.tools]
        print(runner.summary(st, f"generate: motions for {len(arrays['tool'])} goal images; planner "
                                 f"{m['generate.plan.seconds_per_goal']:.3f} s and "
                                 f"{int(m['generate.plan.rollout_steps_per_goal'])} rollout-steps per goal\n"
                                 + "\n".join(lines), {"motions": st.main}))
    return result


def run_goal_image(cfg, quiet: bool = False, parent: Optional[str] = None) -> Generated:
    """Plan one motion towards the image at cfg.goal_image (tba/evaluation/goal_image.py `plan_for`)."""
    image = goal_image_io.load(cfg.goal_image, (cfg.scene.camera.height, cfg.scene.camera.width))
    key = cache.key(STAGE + "-image", VERSION, {**select(cfg, KEY), "image": goal_image_io.digest(image)},
                    [("tools", tools_stage.cache_key(cfg))], [__name__])
    with runner.begin(cfg, STAGE, key, "generated.npz", tool=cfg.tool.name, run_name="generate-image",
                      parent=parent) as st:
        tracking.set_tag(st.run, "tba.goal_image", str(cfg.goal_image))
        tr = tools_stage.run(cfg, quiet=True, parent=st.run.run_id)
        if st.hit:
            arrays, meta = load_arrays(st.main, what="generated motion")
        else:
            kn = known(cfg, tr, st.run.run_id, [cfg.tool.name])
            arrays, metrics = goal_image_io.plan_for(cfg, tr, kn, image, st.output)
            st.save_metrics(metrics)
            meta = {"format": FORMAT, "version": VERSION, "cache_key": key, "methods": ["plan"], "per_pose": {}}
            artifacts.save_arrays(st.main, arrays, meta)
        st.publish()
    if not quiet:
        m = st.metrics
        print(runner.summary(st, f"generate: a motion for {cfg.goal_image} with tool {cfg.tool.name}; planning loss "
                                 f"{m['generate.plan_loss']:.5f}; executed, the object moved "
                                 f"{m['generate.executed_shift_px']:.2f} px",
                             {"motion": st.outputs / "tables" / "planned_motion.csv",
                              "figure": st.outputs / "figures" / "goal_image_plan.png (start | goal | predicted | executed)"}))
    return Generated(arrays, ["plan"], st.main, key, st.hit, st.run.run_id, st.metrics, tr,
                     {cfg.tool.name: goals.goal_config(cfg, 1)})
