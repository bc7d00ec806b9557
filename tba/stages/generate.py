"""Stage `generate`: motions from goal images (docs/method.md, "Generation").

For every tool of eval.tools, a goal set (tba/sim/goals.py: episodes babbled with
eval.goal_seed whose object moved) and, per goal, the motion each method of eval.methods
proposes (tba/evaluation/methods/: the planner, random shooting, the nearest training motion,
the simulator oracle, the goal's own motion, no motion). The evaluate stage executes them.

With `goal_image=PATH` it plans one motion for a goal image the user supplies instead, from
the tool's first initial pose, and writes it (tables/planned_motion.csv).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Optional

from tba import artifacts, cache, tracking
from tba.artifacts import load_arrays
from tba.config import keyed, select
from tba.evaluation import goal_image as goal_image_io
from tba.evaluation import known as known_
from tba.evaluation import methods as methods_
from tba.evaluation import proposals
from tba.model import pb_phases
from tba.sim import execute, goals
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
                babble = lambda c: babble_stage.run(c, quiet=True, parent=pid).arrays  # noqa: E731
                arrays, metrics, gcfgs = proposals.propose_all(cfg, tool_cfgs(cfg), tr, kn, methods, pool_for, babble)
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
