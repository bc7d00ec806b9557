"""Stage `generate`: motions from goal images (docs/method.md, "Planning from a goal image").

For every tool of eval.tools, a goal set (tba/sim/goals.py: episodes babbled with
eval.goal_seed whose object moved) and, per goal, the motion each method of eval.methods
proposes (tba/evaluation/proposals.py, the methods in tba/evaluation/methods/: the planner,
random shooting, the nearest training motion, the simulator oracle, the goal's own motion, no
motion). The evaluate stage executes them. A goal image of the user's own is the goal_image
stage's (`goal_image=PATH`).
"""

from __future__ import annotations

from tba import artifacts
from tba.artifacts import load_arrays
from tba.evaluation import known, proposals
from tba.evaluation import methods as methods_
from tba.sim import execute, goals
from tba.stages import data as datasets
from tba.stages.entry import Entry
from tba.stages.stage import Stage

STAGE = "generate"
VERSION = 2
FORMAT = proposals.FORMAT
MAIN = "generated.npz"
# the MLflow metrics of its run, by tool only in the run's metrics.csv (tracking.headline)
HEADLINE = ("generate.*",)


def tool_cfgs(cfg) -> dict:
    return {t: datasets.tool_cfg(cfg, t, "eval.tools") for t in cfg.eval.tools}  # shared: copy to change


def inputs(cfg) -> dict:
    # the goal sets enter the key by their first babbling config; proposals babble them as it goes
    return {"tools": ("tools", cfg), **{f"goals:{t}": ("babble", goals.goal_config(c, 1))
                                        for t, c in tool_cfgs(cfg).items()}}


def code(cfg) -> list[str]:
    return [methods_.source_module(m) for m in methods_.selected(cfg)]


def compute(cfg, st: Entry, ins) -> None:
    methods, tr = methods_.selected(cfg), ins["tools"]
    babble = lambda c: ins.result("babble", c).arrays  # noqa: E731
    with execute.pool_on_demand(cfg) as pool_for:
        new_tool = lambda t: babble(datasets.tool_cfg(cfg, t, "eval.tools"))  # noqa: E731  (one tools never saw)
        kn = known.with_new_tools(cfg, tr, list(cfg.eval.tools), new_tool)
        arrays, metrics, gcfgs = proposals.propose_all(cfg, tool_cfgs(cfg), tr, kn, methods, pool_for, babble,
                                                        datasets.world)
    st.save_metrics(metrics)
    meta = {"format": FORMAT, "version": VERSION, "cache_key": st.key, "methods": [m.name for m in methods],
            "per_pose": {t: int(gc.babble.sequences_per_pose) for t, gc in gcfgs.items()}}
    artifacts.save_arrays(st.main, arrays, meta)


def load(cfg, st: Entry, ins) -> proposals.Generated:
    arrays, meta = load_arrays(st.main, what="generated motions")
    gcfgs = {t: goals.goal_config(tc, int(meta["per_pose"][t])) for t, tc in tool_cfgs(cfg).items()}
    return proposals.Generated(arrays, list(meta["methods"]), st.main, st.key, st.hit, st.run_id, st.metrics,
                               ins["tools"], gcfgs)


def summary(cfg, r: proposals.Generated, st: Entry) -> tuple[str, dict]:
    m = st.metrics
    lines = [f"  {t:<5} {int(m[f'generate.goals.{t}'])} goals, planning loss {m[f'generate.plan_loss.{t}']:.5f}"
             + (f" (nearest training motion {m[f'generate.nearest_loss.{t}']:.5f})"
                if f"generate.nearest_loss.{t}" in m else "") for t in cfg.eval.tools]
    return (f"generate: motions for {len(r.arrays['tool'])} goal images; planner "
            f"{m['generate.plan.seconds_per_goal']:.3f} s and {int(m['generate.plan.rollout_steps_per_goal'])} "
            f"rollout-steps per goal\n" + "\n".join(lines), {"motions": st.main})


SPEC = Stage(STAGE, VERSION, MAIN, inputs=inputs, compute=compute, load=load,
             summary=summary, headline=HEADLINE, code=code)
