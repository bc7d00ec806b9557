"""Method `replan`: the paper's planner, corrected by the world as the motion runs. The first
motion is the paper planner's; then, after every plan.replan_every samples, the motion so far
is executed in the simulator, the camera frames and joints it produced up to there become the
observed prefix, Cs(0) and PB are fitted again so that the closed-loop rollout reproduces that
prefix and ends at the goal (tba/model/plan.py `plan_from_prefix`), and the rest of the motion
is taken from the new rollout. With replan_every >= T - 1 it is the paper's plan."""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
import torch

from tba.config import AT_LEAST_1, NON_NEGATIVE, setting
from tba.evaluation import execution
from tba.evaluation import figures as eval_figures
from tba.evaluation import known as kn_
from tba.evaluation.methods import Context, Goals, Method, Role, device, paper
from tba.model import plan as planner
from tba.model import teacher
from tba.sim import execute


@dataclass
class Settings:
    """plan.*: after every replan_every samples of the motion are executed, the camera frames
    and joints seen so far re-fit Cs(0) and PB (replan_iterations Adam steps) and the rest of
    the motion is planned again; replan_every >= babble.samples - 1: one plan, no re-planning."""

    replan_every: int = setting(5, AT_LEAST_1)  # samples executed between two looks (assumed)
    replan_iterations: int = setting(25, NON_NEGATIVE)  # Adam steps per look (the planner's own count, assumed)


def observe(ctx: Context, g: Goals, samples: np.ndarray, s: int) -> np.ndarray:
    """(B, s + 1, io) what executing `samples` shows up to sample s: each frame's features and
    the measured joints, normalised as the model's teacher."""
    # run to sample s only: the set-points up to there are those of the whole motion's
    jobs = [execute.Job(g.start_joints[i], samples[i], g.object_xy[i], keep=True, until=s) for i in range(len(samples))]
    outs = execute.execute(g.gc, jobs, ctx.pool(len(jobs)), label=f"replan {g.tool}: execute to sample {s}")
    seen = {"images": np.stack([o["images"][: s + 1] for o in outs]),
            "joints": np.stack([o["joints"][: s + 1] for o in outs]), "joint_range": kn_.joint_range(ctx.cfg)}
    return teacher.make(ctx.extractor, seen, np.arange(len(samples))).numpy()


def propose(ctx: Context, g: Goals, name: str) -> dict:
    cfg, p, dev = ctx.cfg, ctx.cfg.plan, device()
    T, J = cfg.babble.samples, g.start_joints.shape[1]
    t0 = time.perf_counter()
    first = paper.plan_goals(cfg, ctx.model, ctx.known, g.tool, g.x0, g.goal_f, g.start_joints)
    samples, cs0, pb, loss = first["samples"].copy(), first["cs0"], first["pb"], first["loss"]
    steps, episodes = first["steps"].copy(), np.zeros(len(samples), np.int64)
    prior = ctx.known.prior if p.prior > 0 else None
    model = ctx.model.to(dev)
    for s in range(p.replan_every, T - 1, p.replan_every):
        observed = observe(ctx, g, samples, s)
        episodes += 1
        pred, cs0_t, pb_t, loss_t = planner.plan_from_prefix(
            model, torch.from_numpy(g.x0).to(dev), torch.from_numpy(g.goal_f).to(dev), torch.from_numpy(observed).to(dev),
            T - 1, p.replan_iterations, p.lr, torch.from_numpy(cs0).float(), torch.from_numpy(pb).float(), p.loss_steps,
            prior)
        q = teacher.joint_angles(pred[:, :, -J:].cpu().numpy(), kn_.joint_range(cfg))  # (B, T - 1, J): frames 1 .. T-1
        samples[:, s + 1:] = q[:, s:]  # the executed prefix stays; the rest is the new plan's
        cs0, pb, loss = cs0_t.cpu().numpy(), pb_t.cpu().numpy(), loss_t.cpu().numpy()
        steps += (T - 1) * (2 * p.replan_iterations + 1)
    model.cpu()
    B = len(samples)
    return {"samples": samples, "loss": loss, "steps": steps, "seconds": np.full(B, (time.perf_counter() - t0) / B),
            "sim_episodes": episodes, "cs0": cs0, "pb": pb}


def recovery(cfg, gen, table, pool_for, output) -> None:
    """Filmstrips of the goals the first plan missed and re-planning reached (figures/replan_recovery.png)."""
    r = cfg.eval.headline_radii[0]
    rows = eval_figures.recovered(table, gen.arrays, r, cfg.eval.example_goals)
    if not rows:
        return
    seen = execution.frames(gen, rows, ["plan", "replan"], pool_for)
    err = table.set_index(["method", "tool", "goal"]).error_px
    a = gen.arrays
    labels = [f"{a['tool'][i]} goal {a['goal'][i]} ({err['plan', a['tool'][i], a['goal'][i]]:.1f} -> "
              f"{err['replan', a['tool'][i], a['goal'][i]]:.1f} px)" for i in rows]
    eval_figures.recovery(output("figures", "replan_recovery.png"), a["goal_image"][rows], seen["plan"], seen["replan"],
                          labels, cfg.babble.sample_period_s, f"the first plan missed by more than {r:g} px, "
                          f"re-planning every {cfg.plan.replan_every} samples reached the goal")


METHOD = Method("replan", propose, uses_simulator=True, role=Role.planner, label="re-planning (beyond the paper)",
                settings={"plan": Settings}, figures=recovery)
