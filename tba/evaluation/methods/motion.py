"""Method `motion`: planning over the motion itself. The cross-entropy method over the
babbling family's via-poses, each candidate's outcome predicted by the forward model with the
tool's PB and the nearest training motion's Cs(0) (tba/model/plan.py `cem`)."""

from __future__ import annotations

import time

import numpy as np
import torch

from tba.evaluation import known as kn_
from tba.evaluation import motions
from tba.evaluation.methods import Context, Goals, Method, Role, device
from tba.model import plan as planner
from tba.model import teacher


def rollout_steps(p, T: int) -> int:
    return p.cem_iterations * p.candidates * (T - 1)


def plan_motions(cfg, model, known: kn_.Known, tool: str, x0: np.ndarray, goal_f: np.ndarray,
                 start_joints: np.ndarray, seeds: np.ndarray) -> dict:
    """Every goal of one tool, in batches of plan.batch; returns what paper.plan_goals does."""
    p, bab, dev, jr = cfg.plan, cfg.babble, device(), kn_.joint_range(cfg)
    box = [np.broadcast_to(np.array(v, float), (bab.random_poses, len(v))) for v in (bab.pose_low, bab.pose_high)]
    model = model.to(dev)
    near = kn_.nearest_training(known, goal_f, start_joints)[:, 0]
    out = {k: [] for k in ("samples", "loss", "restart", "prediction", "cs0", "pb")}
    seconds, steps = [], 0
    for s in range(0, len(x0), p.batch):
        b = slice(s, s + p.batch)
        n = len(x0[b])
        initial = np.repeat(start_joints[b], p.candidates, 0)  # (n N, J): each candidate's goal's start pose
        normalised = lambda poses: teacher.normalise_joints(motions.through_poses(bab, initial, poses), jr)  # noqa: E731
        start, cs0 = torch.from_numpy(x0[b]).to(dev), torch.from_numpy(known.cs0[near[b]]).float().to(dev)
        pb = torch.from_numpy(np.repeat(known.pb[tool][None], n, 0)).float().to(dev)
        t0 = time.perf_counter()
        poses, loss, steps = planner.cem(model, start, torch.from_numpy(goal_f[b]).to(dev), normalised, *box, cs0, pb,
                                         p.candidates, p.cem_iterations, min(p.elite, p.candidates),
                                         np.random.default_rng([*map(int, seeds[s]), 11]), p.loss_steps)
        samples = motions.through_poses(bab, start_joints[b], poses)  # (n, T, J) rad
        with torch.no_grad():
            pred = planner.follow(model, start, torch.from_numpy(teacher.normalise_joints(samples, jr)).to(dev), cs0, pb)
        seconds += [(time.perf_counter() - t0) / n] * n
        for k, v in (("samples", samples), ("loss", loss), ("restart", np.zeros(n, np.int64)),
                     ("prediction", pred.cpu().numpy()), ("cs0", cs0.cpu().numpy()), ("pb", pb.cpu().numpy())):
            out[k].append(np.asarray(v))
    model.cpu()
    got = {k: np.concatenate(v) for k, v in out.items()}
    return {**got, "steps": np.full(len(x0), steps), "seconds": np.array(seconds)}


def propose(ctx: Context, g: Goals, name: str) -> dict:
    return plan_motions(ctx.cfg, ctx.model, ctx.known, g.tool, g.x0, g.goal_f, g.start_joints, g.seeds)


METHOD = Method("motion", propose, role=Role.planner, label="the motion planner (`motion`, beyond the paper)")
