"""Method `outcome`: random shooting through a learned outcome model instead of the MTRNN
(beyond the paper). eval.outcome_candidates babbling-style motions per goal, drawn as
shooting draws them; each one's final features predicted by tba/model/outcome.py from the
goal's start frame, the motion and the tool's PB; the one whose prediction comes closest to
the goal image's features is kept. Method `outcome_px` (methods/outcome_px.py) keeps the one
whose predicted object pixel comes closest to the goal image's, both read through the pixel
readout: the one criterion that looks at the object alone, at the price of the readout's
labels. The outcome model learns from the PB training sequences (their first and last
frames' features, recorded joints and fitted PB), so it sees what the MTRNN saw and nothing
else; an unseen tool is told apart by its recognised PB alone. It runs no MTRNN rollout-step:
its cost is its seconds."""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from tba.config import AT_LEAST_1, setting
from tba.evaluation import known as kn_
from tba.evaluation import motions
from tba.evaluation.methods import Context, Goals, Method
from tba.features import readout as readout_
from tba.model import outcome
from tba.model import teacher


@dataclass
class Settings:
    """eval.*: methods outcome and outcome_px."""

    outcome_candidates: int = setting(256, AT_LEAST_1, key="generate")  # babbling-style motions per goal (assumed)
    # ... and the trees of their outcome model (tba/model/outcome.py; assumed)
    outcome_trees: int = setting(300, AT_LEAST_1, key="generate")


def propose(ctx: Context, g: Goals, name: str, by_px: bool = False) -> dict:
    cfg, n, F = ctx.cfg, ctx.cfg.eval.outcome_candidates, ctx.extractor.n_features
    reader = ctx.readout()[0] if by_px else None
    goal_px = readout_.predict(reader, g.goal_f) if by_px else None  # (B, 2) the goal's object, read
    kn, jr = ctx.known, kn_.joint_range(ctx.cfg)
    # fitted per tool's call (seconds; the same trees every time): what the MTRNN's PB saw
    model = outcome.fit(teacher.normalise_joints(kn.joints, jr), kn.first_features, kn.row_pb, kn.final_features,
                        cfg.eval.outcome_trees, cfg.mtrnn.seed)
    pb = kn.pb[g.tool]
    samples, losses, seconds = [], [], []
    for b in range(len(g.x0)):
        t0 = time.perf_counter()
        m = motions.babbling_motions(cfg.babble, g.start_joints[b], n, np.random.default_rng(g.seeds[b]))  # (n, T, J)
        f0 = np.repeat(g.x0[b:b + 1, :F], n, 0)  # (n, F) the start frame's features
        final = outcome.predict(model, teacher.normalise_joints(m, jr), f0, np.repeat(pb[None], n, 0))  # (n, F)
        if by_px:  # (n,) squared pixel distance of each predicted object from the goal's
            loss = ((readout_.predict(reader, final) - goal_px[b]) ** 2).sum(1)
        else:  # (n,) feature error, as every model-based method scores a candidate
            loss = ((final - g.goal_f[b]) ** 2).mean(1)
        best = int(loss.argmin())
        samples.append(m[best])
        losses.append(float(loss[best]))
        seconds.append(time.perf_counter() - t0)
    return {"samples": np.stack(samples), "loss": np.array(losses),
            "steps": np.zeros(len(samples), np.int64), "seconds": np.array(seconds)}


def propose_px(ctx: Context, g: Goals, name: str) -> dict:
    return propose(ctx, g, name, by_px=True)


METHOD = Method("outcome", propose, label="shooting through a random-forest outcome model",
                settings={"eval": Settings})
