"""Stage `ladder`: the forward-model ladder of one body (docs/method.md, "The forward-model
ladder"): every rung's final object error on held-out babbling of eval.goal_seed, per tool,
on the motions that moved the object beside "it stays", and on those that left it still (the
motions whose object the camera shows at start and end, as a goal's must).

Reads the image-free rungs' predictions (the rungs stage, shared by every body of the same
babbling) and the tools result, adds the two rungs that read images (the true final frame
read, the body at the tool's PB: the centroid a goal's plan starts from, recognised here for
a tool the tools stage never saw) and logs ladder.* (tba/evaluation/ladder.py), the per-motion
table (tables/ladder_motions.csv) and the ladder itself (tables/ladder.md).
"""

from __future__ import annotations

from dataclasses import dataclass

import pandas as pd

from tba import artifacts
from tba.evaluation import known, ladder
from tba.features import readout
from tba.report.text import md_table
from tba.stages import data as datasets
from tba.stages.entry import Entry
from tba.stages.stage import Stage

STAGE = "ladder"
VERSION = 1
MAIN = "ladder_motions.csv"
# the MLflow metrics of its run, by tool only in the run's metrics.csv (tracking.headline)
HEADLINE = ("ladder.*",)


@dataclass
class Ladder:
    metrics: dict
    table: pd.DataFrame  # one row per (tool, rung, held-out motion)


def inputs(cfg) -> dict:
    return {"rungs": ("rungs", cfg), "tools": ("tools", cfg),
            **{f"held:{t}": ("babble", datasets.heldout_cfg(cfg, t)) for t in cfg.ladder.tools}}


def compute(cfg, st: Entry, ins) -> None:
    tr, rungs = ins["tools"], ins["rungs"]
    # a tool the tools stage never saw gets its PB recognised on its babbling, as evaluate's do
    new_tool = lambda t: ins.result("babble", datasets.tool_cfg(cfg, t, "ladder.tools")).arrays  # noqa: E731
    kn = known.with_new_tools(cfg, tr, list(cfg.ladder.tools), new_tool)
    feat = tr.body.features
    reader, _ = readout.for_extractor(cfg, feat.extractor, feat.arrays)
    held = {t: ins[f"held:{t}"].arrays for t in cfg.ladder.tools}
    predicted = {}
    for t in cfg.ladder.tools:
        predicted[t] = {**rungs.predicted[t], **ladder.body_rungs(tr.model, feat.extractor, reader, kn.pb[t], held[t],
                                                                  cfg.mtrnn.recognition_epochs, cfg.mtrnn.pb_lr)}
    view = {t: ladder.in_view(datasets.heldout_cfg(cfg, t), held[t]) for t in cfg.ladder.tools}
    t = ladder.table(predicted, held, view, cfg.ladder.moved_px, cfg.ladder.still_px)
    st.save_metrics(ladder.metrics(t))
    artifacts.write_text(st.output("tables", "ladder.md"), md_table(ladder.summary(t)))
    artifacts.write_text(st.main, t.to_csv(index=False))


def load(cfg, st: Entry, ins) -> Ladder:
    return Ladder(st.load_metrics() if not st.metrics else st.metrics, pd.read_csv(st.main))


def summary(cfg, r: Ladder, st: Entry) -> tuple[str, dict]:
    m = r.metrics
    line = lambda rung: (f"  {rung:<9} moved {m[f'ladder.{rung}.moved_px.all']:5.2f} px "  # noqa: E731
                         f"({m[f'ladder.{rung}.moved_x_stays.all']:.2f}x stays, worst tool "
                         f"{m[f'ladder.{rung}.worst_x_stays']:.2f}x), still {m[f'ladder.{rung}.still_px.all']:.2f} px")
    return (f"ladder: final object error on {int(m['ladder.motions.moved.all'])} held-out motions that moved it "
            f"and {int(m['ladder.motions.still.all'])} that left it still (eval.goal_seed's babbling)\n"
            + "\n".join(line(rung) for rung in ladder.RUNGS), {"ladder": st.outputs / "tables" / "ladder.md",
                                                                "motions": st.main})


SPEC = Stage(STAGE, VERSION, MAIN, inputs=inputs, compute=compute,
             load=load, summary=summary, headline=HEADLINE)
