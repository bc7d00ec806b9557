"""Stage `evaluate`: every generated motion executed in the simulator and scored
(docs/method.md, "Evaluation").

Runs or reuses `generate`, then executes each goal's motions of every method of
eval.methods (tba/evaluation/execution.py) with the goal's tool, start pose and object
start. The outcome is the object's true final position projected into the image, against
the goal episode's; never the model's prediction.

Logs: success against radius with Wilson intervals per method and tool (cluster intervals
over all tools), median final error, paired comparisons of the planner with each other method
(tba/evaluation/scoring.py), where the error comes from (attribution, the chain in pixels),
cost per method, a per-goal table (tables/goals.csv) from which every rate can be
recomputed, Figs 17-23 and a Rerun recording of example goals.
"""

from __future__ import annotations

from typing import Optional

import numpy as np

from tba import artifacts, cache, tracking
from tba.config import keyed, select
from tba.evaluation import attribution, chain, execution, scoring
from tba.evaluation import figures as eval_figures
from tba.evaluation import methods as methods_
from tba.evaluation.record import record
from tba.features import readout
from tba.sim import execute, visibility
from tba.stages import babble as babble_stage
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
    scale = visibility.cm_per_px(cfg)
    with execute.pool_on_demand(cfg) as pool_for:
        worlds = {t: babble_stage.cache_payload(gc) for t, gc in gen.goal_cfgs.items()}
        final, outcomes, simulated = execution.execute_methods(cfg, gen, methods, pool_for, worlds)
        table = scoring.goal_table(cfg, gen, final, scale)
        if "replan" in gen.methods:  # goals the first plan missed and re-planning reached, as filmstrips
            _recovery(st.output("figures", "replan_recovery.png"), cfg, gen, table, pool_for)
    metrics, curves = scoring.success_metrics(cfg, table)
    metrics.update(scoring.paired_metrics(cfg, table))
    metrics.update(scoring.cost_metrics(table))
    metrics.update({f"eval.simulated.{m}": float(n) for m, n in simulated.items()})  # 0: outcomes reused
    attr, per_goal = attribution.attribution(cfg, gen, outcomes["images"])
    metrics.update(attr)
    metrics["eval.cm_per_px"] = scale
    metrics.update(scoring.left_out_metrics(gen.metrics, list(cfg.eval.tools)))
    metrics["eval.visible_margin_px"] = gen.metrics["generate.visible_margin_px"]
    outside = scoring.distance_to_trained_cm(cfg, gen.arrays["object_xy"])
    metrics["eval.start_outside_trained_cm.min"] = float(outside.min())
    metrics["eval.start_outside_trained_cm.median"] = float(np.median(outside))
    reader, usual = readout.for_extractor(cfg, gen.tools.body.features.extractor, gen.tools.body.features.arrays)
    pos, own = chain.positions(reader, gen.tools.model, gen.arrays, cfg.mtrnn.recognition_epochs, cfg.mtrnn.pb_lr)
    per_goal.update(chain.columns(pos, usual, gen.arrays["start_px"], gen.arrays["goal_px"], final["plan"]))
    per_goal.update(chain.feature_columns(own, gen.arrays["goal_teacher"], attribution.mean_training_features(gen.tools)))
    for k, v in per_goal.items():  # the per-goal attribution and chain beside the planner's rows
        table.loc[table.method == "plan", k] = v
    metrics.update(chain.metrics(table[table.method == "plan"]))
    metrics.update(chain.predicted_metrics(table))
    metrics["eval.trajectory_distance_rad.median"] = eval_figures.draw(st.output, cfg, gen, curves, outcomes)
    st.metrics = metrics
    artifacts.write_text(st.output("tables", "success.md"), scoring.summary_table(cfg, metrics, gen.methods))
    artifacts.write_text(st.output("tables", "goals.csv"), table.to_csv(index=False))
    artifacts.write_text(st.output("tables", "curves.csv"), curves.to_csv(index=False))
    record(st.output("recordings", "evaluate.rrd"), cfg, gen, outcomes, st.run.run_id)
    st.save_metrics(st.metrics)
    artifacts.write_text(st.main, "done\n")


def _recovery(path, cfg, gen, table, pool_for) -> None:
    r = cfg.eval.headline_radii[0]
    rows = eval_figures.recovered(table, gen.arrays, r, cfg.eval.example_goals)
    if not rows:
        return
    seen = execution.frames(gen, rows, ["plan", "replan"], pool_for)
    err = table.set_index(["method", "tool", "goal"]).error_px
    a = gen.arrays
    labels = [f"{a['tool'][i]} goal {a['goal'][i]} ({err['plan', a['tool'][i], a['goal'][i]]:.1f} -> "
              f"{err['replan', a['tool'][i], a['goal'][i]]:.1f} px)" for i in rows]
    eval_figures.recovery(path, a["goal_image"][rows], seen["plan"], seen["replan"], labels, cfg.babble.sample_period_s,
                          f"the first plan missed by more than {r:g} px, re-planning every {cfg.plan.replan_every} "
                          f"samples reached the goal")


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
