"""Stage `evaluate`: every generated motion executed in the simulator and scored
(docs/method.md, "Evaluation").

Reads the generated motions, then executes each goal's motions of every method of
eval.methods (tba/evaluation/execution.py) with the goal's tool, start pose and object
start. The outcome is the object's true final position projected into the image, against
the goal episode's; never the model's prediction.

Logs (computed by tba/evaluation/evaluate.py): success against radius with Wilson intervals
per method and tool (cluster intervals over all tools), median final error, paired
comparisons of the planner with each other method (tba/evaluation/scoring.py), where the
error comes from (attribution, the chain in pixels), cost per method, a per-goal table
(tables/goals.csv) from which every rate can be
recomputed, Figs 17-23 and a Rerun recording of example goals.
"""

from __future__ import annotations

from dataclasses import dataclass

from tba import artifacts, tracking
from tba.evaluation import evaluate as evaluation
from tba.evaluation import ladder
from tba.evaluation import methods as methods_
from tba.evaluation import scoring
from tba.evaluation.record import record
from tba.stages import data as datasets
from tba.stages.entry import Entry
from tba.stages.stage import Stage

STAGE = "evaluate"
VERSION = 2
MAIN = "evaluated.txt"
# the MLflow metrics of its run (the rest, every tool, radius, bound and test, are in the run's
# metrics.csv; tracking.headline): over all tools at the headline radii ({R}) every method's
# success, the planner's clustered interval and its paired test against each method (Holm p),
# the chain's links beside their trivial answers, and the ladder's rungs (x "it stays", still
# objects): 71 names with fig17's nine methods, 6 more a method
HEADLINE = ("eval.success.all.{R}", "eval.*.success.all.{R}", "eval.success.all.{R}.cluster_lo",
            "eval.success.all.{R}.cluster_hi", "eval.compare.*.all.{R}.p_holm",
            "eval.chain.*.all", "eval.ladder.*.moved_x_stays.all", "eval.ladder.*.still_px.all",
            "eval.ladder.*.worst_x_stays", "eval.goals.all", "eval.final_error_px.all", "eval.cm_per_px")


@dataclass
class Evaluated:
    metrics: dict
    generated: object  # the generate stage's Generated
    stage: Entry  # its cache entry (dir, outputs) and its MLflow run (run)

    def __getattr__(self, name: str):
        if name == "stage":  # not yet set (a copy being made): no recursion
            raise AttributeError(name)
        return getattr(self.stage, name)


def inputs(cfg) -> dict:
    return {"generate": ("generate", cfg), "ladder": ("ladder", cfg)}


def compute(cfg, st: Entry, ins) -> None:
    gen, methods = ins["generate"], methods_.selected(cfg)
    rungs = ladder.headline(ins["ladder"].metrics)  # the chain's link (b), rung by rung
    worlds = {t: datasets.world(gc) for t, gc in gen.goal_cfgs.items()}
    metrics, tables, outcomes = evaluation.evaluate(cfg, gen, methods, worlds, st.output)
    st.save_metrics({**metrics, **rungs})
    record(st.output("recordings", "evaluate.rrd"), cfg, gen, outcomes, st.run.run_id)
    for name, text in tables.items():
        artifacts.write_text(st.output("tables", name), text)
    artifacts.write_text(st.main, "done\n")


def load(cfg, st: Entry, ins) -> Evaluated:
    return Evaluated(st.metrics, ins["generate"], st)


def log(cfg, st: Entry, r: Evaluated) -> None:
    tracking.set_tag(st.run, "tba.goal_set", scoring.goal_set(cfg))
    for m in methods_.selected(cfg):  # what each method uses, beside its results
        tracking.set_tag(st.run, f"tba.method.{m.name}", m.flags())


def summary(cfg, r: Evaluated, st: Entry) -> tuple[str, dict]:
    m = st.metrics
    return (f"evaluate: {int(m['eval.goals.all'])} goals ({scoring.goal_set(cfg)}), {cfg.features.kind.value} "
            f"features; % of goals within 2 / 4 px of the goal's object position, 1 px = {m['eval.cm_per_px']:.2f} cm\n"
            + scoring.compact_table(cfg, m, r.generated.methods).rstrip()
            + "\n" + scoring.chain_line(m) + scoring.left_out_line(m, list(cfg.eval.tools)).rstrip(),
            {"table": st.outputs / "tables" / "success.md", "goals": st.outputs / "tables" / "goals.csv",
             "figure": st.outputs / "figures" / "fig17_success_vs_radius.png",
             "recording": st.outputs / "recordings" / "evaluate.rrd"})


SPEC = Stage(STAGE, VERSION, MAIN, inputs=inputs, compute=compute, load=load,
             summary=summary, headline=HEADLINE, log=log)
