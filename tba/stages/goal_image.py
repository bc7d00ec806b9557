"""Stage `goal_image`: one motion planned for a goal image the user supplies (`tba
stage=generate goal_image=PATH`), from the tool's first initial pose, executed and written
(tables/planned_motion.csv; tba/evaluation/goal_image.py `plan_for`)."""

from __future__ import annotations

from tba import artifacts, tracking
from tba.artifacts import load_arrays
from tba.config import select
from tba.evaluation import goal_image as goal_image_io
from tba.evaluation import known
from tba.evaluation.proposals import FORMAT, Generated
from tba.schema import keyed
from tba.sim import goals
from tba.stages import data as datasets
from tba.stages.entry import Entry
from tba.stages.stage import Stage

STAGE = "goal_image"
VERSION = 2
MAIN = "generated.npz"
# the MLflow metrics of its run, by tool only in the run's metrics.csv (tracking.headline)
HEADLINE = ("generate.*",)


def inputs(cfg) -> dict:
    return {"tools": ("tools", cfg)}


def _image(cfg):
    return goal_image_io.load(cfg.goal_image, (cfg.scene.camera.height, cfg.scene.camera.width))


def payload(cfg) -> dict:
    return {**select(cfg, keyed("generate")), "image": goal_image_io.digest(_image(cfg))}


def compute(cfg, st: Entry, ins) -> None:
    tr = ins["tools"]
    babble = lambda t: ins.result("babble", datasets.tool_cfg(cfg, t, "eval.tools")).arrays  # noqa: E731
    arrays, metrics = goal_image_io.plan_for(cfg, tr, known.with_new_tools(cfg, tr, [cfg.tool.name], babble),
                                             _image(cfg), st.output)
    st.save_metrics(metrics)
    artifacts.save_arrays(st.main, arrays, {"format": FORMAT, "version": VERSION, "cache_key": st.key,
                                            "methods": ["plan"], "per_pose": {}})


def load(cfg, st: Entry, ins) -> Generated:
    arrays, _ = load_arrays(st.main, what="generated motion")
    return Generated(arrays, ["plan"], st.main, st.key, st.hit, st.run_id, st.metrics, ins["tools"],
                     {cfg.tool.name: goals.goal_config(cfg, 1)})


def tool(cfg) -> str:
    return cfg.tool.name


def run_name(cfg) -> str:
    return "generate-image"


def log(cfg, st: Entry, r: Generated) -> None:
    tracking.set_tag(st.run, "tba.goal_image", str(cfg.goal_image))


def summary(cfg, r: Generated, st: Entry) -> tuple[str, dict]:
    m = st.metrics
    return (f"generate: a motion for {cfg.goal_image} with tool {cfg.tool.name}; planning loss "
            f"{m['generate.plan_loss']:.5f}; executed, the object moved {m['generate.executed_shift_px']:.2f} px",
            {"motion": st.outputs / "tables" / "planned_motion.csv",
             "figure": st.outputs / "figures" / "goal_image_plan.png (start | goal | predicted | executed)"})


SPEC = Stage(STAGE, VERSION, MAIN, inputs=inputs, compute=compute, load=load,
             summary=summary, headline=HEADLINE, payload=payload, log=log, tool=tool, run_name=run_name)
