"""Method `paper`: the paper's planner. Every weight fixed, BPTT on each goal's Cs(0) and PB
through the closed loop from the goal episode's first frame, so that the final predicted
features match the goal image's (tba/model/plan.py `plan`). Restarts start from the Cs(0) of
the plan.restarts nearest distinct training motions and the PB the tool has on them
(tba/evaluation/known.py `restart_points`)."""

from __future__ import annotations

import time

import numpy as np
import torch

from tba.evaluation import known as kn_
from tba.evaluation.methods import Context, Goals, Method, Role, device
from tba.model import plan as planner
from tba.model import teacher


def rollout_steps(p, T: int) -> int:
    """Model steps per goal, forward and backward, every restart and iteration (as plan() counts them)."""
    return p.restarts * (T - 1) * (2 * p.iterations * bool(len(p.optimise)) + 1)


def plan_goals(cfg, model, known: kn_.Known, tool: str, x0: np.ndarray, goal_f: np.ndarray,
               start_joints: np.ndarray) -> dict:
    """Every goal of one tool, in batches of plan.batch: {samples (B, T, J) rad, loss, steps,
    seconds, restart, prediction (B, T - 1, io), cs0, pb}."""
    p, dev = cfg.plan, device()
    T, J = cfg.babble.samples, start_joints.shape[1]
    model = model.to(dev)
    cs0_all, pb_all = kn_.restart_points(known, tool, goal_f, start_joints, p.restarts)  # (K, B, .)
    out = {k: [] for k in ("samples", "loss", "restart", "prediction", "cs0", "pb")}
    seconds, steps = [], 0
    jr = kn_.joint_range(cfg)
    prior = known.prior if p.prior > 0 else None
    for s in range(0, len(x0), p.batch):
        b = slice(s, s + p.batch)
        n = len(x0[b])
        cs0_init = torch.from_numpy(cs0_all[:, b]).float()  # (K, n, slow)
        pb_init = torch.from_numpy(pb_all[:, b]).float()  # (K, n, pb)
        t0 = time.perf_counter()
        r = planner.plan(model, torch.from_numpy(x0[b]).to(dev), torch.from_numpy(goal_f[b]).to(dev), T - 1,
                         p.iterations, p.lr, cs0_init, pb_init, p.loss_steps, tuple(p.optimise), prior)
        seconds += [(time.perf_counter() - t0) / n] * n
        steps = r.rollout_steps
        pred = r.prediction.cpu().numpy()
        q = teacher.joint_angles(pred[:, :, -J:], jr)  # (n, T - 1, J) joints of frames 1 .. T-1
        out["samples"].append(np.concatenate([start_joints[b, None], q], 1))
        for k, v in (("loss", r.loss), ("restart", r.restart), ("prediction", r.prediction), ("cs0", r.cs0),
                     ("pb", r.pb)):
            out[k].append(v.cpu().numpy())
    model.cpu()
    got = {k: np.concatenate(v) for k, v in out.items()}
    return {**got, "steps": np.full(len(x0), steps), "seconds": np.array(seconds)}


def propose(ctx: Context, g: Goals, name: str) -> dict:
    return plan_goals(ctx.cfg, ctx.model, ctx.known, g.tool, g.x0, g.goal_f, g.start_joints)


METHOD = Method("paper", propose, role=Role.planner, label="the paper's planner (`paper`)")
