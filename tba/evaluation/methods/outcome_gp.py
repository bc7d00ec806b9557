"""Methods `outcome_gp`, `outcome_gp_pb`: planning over the motion itself through the
Gaussian-process outcome model (tba/model/outcome_gp.py; beyond the paper).

eval.gp_candidates babbling-style motions per goal, drawn as random shooting draws them (the
same seeds); the GP predicts where each one leaves the object from its via-poses and the
object's start; the one predicted nearest the goal is kept (with eval.gp_std_weight, nearest in
expectation under the GP's posterior: tba/model/outcome_gp.py `best`). Where the object starts and where
the goal wants it are read off the start frame's and the goal image's features by the pixel
readout; the GP learns from the tool's babbled motions (Known.babbled: a trained tool's PB
training sequences, an unseen tool's recognition sequences) with their recorded object pixels
as targets, the labels the readout learns from too. One GP per initial pose:

- `outcome_gp`: on the goal's tool's own babbled motions (an unseen tool's too: the sequences its
  PB is recognised on);
- `outcome_gp_pb`: on the trained tools' motions together, each motion's PB a further input,
  asked with the goal tool's PB: how much of a tool PB carries to a model that never saw its
  motions.

A goal whose start pose no babbled motion starts from is not attempted (a NaN row). It runs
no MTRNN rollout-step: its cost is its seconds.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from tba.config import AT_LEAST_1, NON_NEGATIVE, setting
from tba.evaluation import motions
from tba.evaluation.methods import Context, Goals, Method, Role
from tba.features import readout as readout_
from tba.model import outcome_gp

POSE_TOLERANCE = 1e-2  # rad: a goal starts from a babbled pose (as the nearest training motion's)



@dataclass
class Settings:
    """eval.*: methods outcome_gp and outcome_gp_pb."""

    # babbling-style motions per goal scored through the GP outcome model (assumed: the density
    # probe's count)
    gp_candidates: int = setting(512, AT_LEAST_1, key="generate")
    # ... and the weight of the GP's posterior variance in a candidate's score: 1, the expected
    # squared miss under the posterior (chosen a priori; seed 1's goals: 0.3-3 alike, 0 far worse)
    gp_std_weight: float = setting(1.0, NON_NEGATIVE, key="generate")

def _motions(ctx: Context, tool: str, shared: bool) -> tuple[dict, bool]:
    """(the babbled motions the GP learns from, whether PB is an input)."""
    kn = ctx.known
    if not shared:
        return kn.babbled[tool], False
    trained = [t for t in ctx.cfg.mtrnn.pb_tools if t in kn.babbled]
    return {k: np.concatenate([kn.babbled[t][k] for t in trained]) for k in kn.babbled[trained[0]]}, True


def _fit(m: dict, rows: np.ndarray, with_pb: bool, seed: int):
    context = m["pb"][rows] if with_pb else None
    return outcome_gp.fit(m["via"][rows], outcome_gp.PX_SCALE * m["start_px"][rows],
                          m["final_px"][rows] - m["start_px"][rows], seed, context)


def propose(ctx: Context, g: Goals, name: str) -> dict:
    cfg, n, F = ctx.cfg, ctx.cfg.eval.gp_candidates, ctx.extractor.n_features
    reader = ctx.readout()[0]
    start_px = readout_.predict(reader, g.x0[:, :F])  # (B, 2) the object where it starts, read
    goal_px = readout_.predict(reader, g.goal_f)  # (B, 2) where the goal image has it, read
    m, with_pb = _motions(ctx, g.tool, name.endswith("_pb"))
    pb = ctx.known.pb[g.tool].astype(np.float64)
    B, T, J = len(g.x0), cfg.babble.samples, len(g.start_joints[0])
    samples, loss = np.full((B, T, J), np.nan, np.float32), np.full(B, np.nan)
    predicted, seconds = np.full((B, 2), np.nan), np.zeros(B)
    same_pose = np.abs(g.start_joints[:, None] - m["initial"][None]).max(-1) < POSE_TOLERANCE  # (B, N)
    for pose in np.unique(same_pose, axis=0):  # the goals that start from one babbled pose
        goals = np.flatnonzero((same_pose == pose).all(1))
        if not pose.any():
            print(f"  {name} {g.tool}: {len(goals)} goals start from a pose no babbled motion starts from; "
                  f"not attempted", flush=True)
            continue
        t0 = time.perf_counter()
        model = _fit(m, np.flatnonzero(pose), with_pb, cfg.mtrnn.seed)
        fit_s = (time.perf_counter() - t0) / len(goals)  # shared by the goals it serves
        for b in goals:
            t0 = time.perf_counter()
            via = motions.babbling_poses(cfg.babble, n, np.random.default_rng(g.seeds[b]))  # (n, P, J)
            start = np.repeat(outcome_gp.PX_SCALE * start_px[b:b + 1], n, 0)
            context = np.repeat(pb[None], n, 0) if with_pb else None
            k, shift, loss[b] = outcome_gp.best(model, via, start, goal_px[b] - start_px[b], context,
                                                cfg.eval.gp_std_weight)
            samples[b] = motions.through_poses(cfg.babble, g.start_joints[b], via[k:k + 1])[0]
            predicted[b] = start_px[b] + shift
            seconds[b] = time.perf_counter() - t0 + fit_s
    return {"samples": samples, "loss": loss, "steps": np.zeros(B, np.int64), "seconds": seconds,
            "predicted_px": predicted}


METHOD = Method("outcome_gp", propose, uses_labels=True, pattern=r"outcome_gp(?:_pb)?", role=Role.planner,
                label="the GP outcome model (`outcome_gp`, beyond the paper)", defaults=("outcome_gp",),
                settings={"eval": Settings})
