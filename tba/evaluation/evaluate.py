"""Every generated motion executed in the simulator and scored (docs/method.md, "Evaluation"):
the per-goal table, success against radius, paired comparisons, cost, where the error comes
from (attribution, the chain in pixels) and Figs 17-23; the evaluate stage stores them.
"""

from __future__ import annotations

import numpy as np

from tba.evaluation import attribution, chain, execution, scoring
from tba.evaluation import figures as eval_figures
from tba.features import readout
from tba.sim import execute, visibility


def evaluate(cfg, gen, methods: list, worlds: dict, output) -> tuple[dict, dict[str, str], dict]:
    """(eval.* metrics, the tables {file name: text}: success.md, the per-goal goals.csv and the
    success curves' curves.csv, the executed outcomes) of the generated motions gen (the
    generate stage's result), each tool's goals run in worlds[tool] (tba/stages/data.py
    `world`: it keys outcomes shared across extractors and bodies); figures are written
    through output(folder, name) -> path."""
    # what the chain's links are read with and set beside, from the training data alone: the
    # pixel readout of the features, the object's usual place, the mean training sequence
    feat = gen.tools.body.features
    mean_training = attribution.mean_training_features(gen.tools)
    reader, usual = readout.for_extractor(cfg, feat.extractor, feat.arrays)
    scale = visibility.cm_per_px(cfg)
    with execute.pool_on_demand(cfg) as pool_for:
        final, outcomes, simulated = execution.execute_methods(cfg, gen, methods, pool_for, worlds)
        table = scoring.goal_table(cfg, gen, final, scale)
        metrics, curves = scoring.success_metrics(cfg, table)
        metrics.update(scoring.paired_metrics(cfg, table))
        metrics.update(scoring.cost_metrics(table))
        metrics.update({f"eval.simulated.{m}": float(n) for m, n in simulated.items()})  # 0: outcomes reused
        metrics["eval.cm_per_px"] = scale
        metrics.update(scoring.left_out_metrics(gen.metrics, list(cfg.eval.tools)))
        metrics["eval.visible_margin_px"] = gen.metrics["generate.visible_margin_px"]
        outside = scoring.distance_to_trained_cm(cfg, gen.arrays["object_xy"])
        metrics["eval.start_outside_trained_cm.min"] = float(outside.min())
        metrics["eval.start_outside_trained_cm.median"] = float(np.median(outside))
        success = scoring.summary_table(cfg, metrics, gen.methods)
        # the simulator's last work, on the scored table: the example goals' frames, a method's figures
        errors = eval_figures.planner_errors(table, gen.arrays)
        shown = eval_figures.examples(errors, gen.arrays["tool"], cfg.eval.headline_radii[-1], cfg.eval.example_goals)
        films = dict(zip(shown, execution.frames(gen, shown, ["plan"], pool_for)["plan"])) if shown else {}
        for m in methods:
            if m.figures is not None:  # a method's own figures (tba/evaluation/methods/: Method.figures)
                m.figures(cfg, gen, table, pool_for, output)
    attr, per_goal = attribution.attribution(cfg, gen, outcomes["images"])
    metrics.update(attr)
    pos, own = chain.positions(reader, gen.tools.model, gen.arrays, cfg.mtrnn.recognition_epochs, cfg.mtrnn.pb_lr)
    per_goal.update(chain.columns(pos, usual, gen.arrays["start_px"], gen.arrays["goal_px"], final["plan"]))
    per_goal.update(chain.feature_columns(own, gen.arrays["goal_teacher"], mean_training))
    for k, v in per_goal.items():  # the per-goal attribution and chain beside the planner's rows
        table.loc[table.method == "plan", k] = v
    metrics.update(chain.metrics(table[table.method == "plan"]))
    metrics.update(chain.predicted_metrics(table))
    metrics.update(eval_figures.draw(output, cfg, gen, curves, outcomes, errors, films))
    tables = {"success.md": success, "goals.csv": table.to_csv(index=False), "curves.csv": curves.to_csv(index=False)}
    return metrics, tables, outcomes

