"""Methods `shoot`, `shoot<N>x`: random shooting with the learned model at N times the
planner's rollout-steps (1 for `shoot`). Babbling-style candidate motions, each predicted by
the forward model with the tool's PB and the nearest training motion's Cs(0); the one whose
predicted final features come closest to the goal's is kept (tba/model/plan.py `shoot`)."""

from __future__ import annotations

import re
import time

import numpy as np
import torch

from tba.evaluation import known as kn_
from tba.evaluation import motions
from tba.evaluation.methods import Context, Goals, Method, device
from tba.model import plan as planner
from tba.model import teacher

PATTERN = r"shoot(?:(\d+)x)?"


def multiple(name: str) -> int:
    n = re.fullmatch(PATTERN, name).group(1)
    return int(n) if n else 1


def name_of(multiple: int) -> str:
    return "shoot" if multiple == 1 else f"shoot{multiple}x"


def shoot_goals(cfg, model, known: kn_.Known, tool: str, x0: np.ndarray, goal_f: np.ndarray,
                start_joints: np.ndarray, candidates: int, seeds: np.ndarray):
    """`candidates` motions per goal: (samples (B, T, J), loss (B,), seconds per goal (B,))."""
    dev, jr = device(), kn_.joint_range(cfg)
    model = model.to(dev)
    near = kn_.nearest_training(known, goal_f, start_joints)[:, 0]
    samples, losses, seconds = [], [], []
    for g in range(len(x0)):
        t0 = time.perf_counter()
        m = motions.babbling_motions(cfg.babble, start_joints[g], candidates, np.random.default_rng(seeds[g]))
        q = torch.from_numpy(teacher.normalise_joints(m, jr)).to(dev)[None]  # (1, N, T, J)
        best, loss = planner.shoot(model, torch.from_numpy(x0[g:g + 1]).to(dev), torch.from_numpy(goal_f[g:g + 1]).to(dev),
                                   q, torch.from_numpy(known.cs0[near[g:g + 1]]).float().to(dev),
                                   torch.from_numpy(known.pb[tool][None]).float().to(dev), cfg.plan.loss_steps)
        samples.append(m[int(best[0])])
        losses.append(float(loss[0]))
        seconds.append(time.perf_counter() - t0)
    model.cpu()
    return np.stack(samples), np.array(losses), np.array(seconds)


def propose(ctx: Context, g: Goals, name: str) -> dict:
    T = ctx.cfg.babble.samples
    n = max(1, multiple(name) * ctx.plan_steps // (T - 1))  # candidates: each costs T - 1 steps
    s, loss, sec = shoot_goals(ctx.cfg, ctx.model, ctx.known, g.tool, g.x0, g.goal_f, g.start_joints, n, g.seeds)
    return {"samples": s, "loss": loss, "steps": np.full(len(s), n * (T - 1)), "seconds": sec}


METHOD = Method("shoot", propose, pattern=PATTERN, label="random shooting", defaults=("shoot", "shoot10x"))
