"""Stage `evaluate`: every generated motion executed in the simulator and scored
(docs/method.md, "Evaluation").

Runs or reuses `generate`, then executes each goal's motions of every method of
eval.methods (tba/evaluation/execution.py) with the goal's tool, start pose and object
start. The outcome is the object's true final position projected into the image, against
the goal episode's; never the model's prediction.

Logs (computed by tba/evaluation/evaluate.py): success against radius with Wilson intervals per method and tool (cluster intervals
over all tools), median final error, paired comparisons of the planner with each other method
(tba/evaluation/scoring.py), where the error comes from (attribution, the chain in pixels),
cost per method, a per-goal table (tables/goals.csv) from which every rate can be
recomputed, Figs 17-23 and a Rerun recording of example goals.
"""

from __future__ import annotations

from typing import Optional

from tba import artifacts, cache, tracking
from tba.config import keyed, select
from tba.evaluation import evaluate as evaluation
from tba.evaluation import methods as methods_
from tba.evaluation import scoring
from tba.evaluation.record import record
from tba.stages import generate as generate_stage
from tba.stages import graph, runner
from tba.validate import validate

STAGE = "evaluate"
VERSION = 2
KEY = keyed(STAGE)  # the settings declared key="evaluate" in tba/config.py


def cache_key(cfg) -> str:
    return graph.memo(STAGE, cfg, lambda: cache.key(STAGE, VERSION, select(cfg, KEY),
                                                    [("generate", generate_stage.cache_key(cfg))], [__name__]))


def _evaluate(cfg, st: runner.Stage, gen, methods: list) -> None:
    metrics, table, curves, outcomes = evaluation.evaluate(cfg, gen, methods, st.output)
    artifacts.write_text(st.output("tables", "success.md"), scoring.summary_table(cfg, metrics, gen.methods))
    artifacts.write_text(st.output("tables", "goals.csv"), table.to_csv(index=False))
    artifacts.write_text(st.output("tables", "curves.csv"), curves.to_csv(index=False))
    record(st.output("recordings", "evaluate.rrd"), cfg, gen, outcomes, st.run.run_id)
    st.save_metrics(metrics)
    artifacts.write_text(st.main, "done\n")


@graph.invocation
def run(cfg, quiet: bool = False, parent: Optional[str] = None):
    validate(cfg)
    methods = methods_.selected(cfg)
    key = cache_key(cfg)
    with runner.begin(cfg, STAGE, key, "evaluated.txt", run_name="evaluate", parent=parent) as st:
        tracking.set_tag(st.run, "tba.goal_set", scoring.goal_set(cfg))
        for m in methods:  # what each method uses, beside its results
            tracking.set_tag(st.run, f"tba.method.{m.name}", m.flags())
        gen = generate_stage.run(cfg, quiet=True, parent=st.run.run_id)
        if not st.hit:
            _evaluate(cfg, st, gen, methods)
        st.publish()
    if not quiet:
        m = st.metrics
        print(runner.summary(st, f"evaluate: {int(m['eval.goals.all'])} goals ({scoring.goal_set(cfg)}), "
                                 f"{cfg.features.kind.value} features; % of goals within 2 / 4 px of the goal's "
                                 f"object position, 1 px = {m['eval.cm_per_px']:.2f} cm\n"
                                 + scoring.compact_table(cfg, m, gen.methods).rstrip()
                                 + "\n" + scoring.chain_line(m) + scoring.left_out_line(m, list(cfg.eval.tools)).rstrip(),
                             {"table": st.outputs / "tables" / "success.md",
                              "goals": st.outputs / "tables" / "goals.csv",
                              "figure": st.outputs / "figures" / "fig17_success_vs_radius.png",
                              "recording": st.outputs / "recordings" / "evaluate.rrd"}))
    return st
