"""Method `plan`: the planner every other method is compared with, the one plan.space picks:
cs0, the paper's (method `paper`), or motion, CEM over motions (method `motion`)."""

from __future__ import annotations

from tba.config import PlanSpace
from tba.evaluation.methods import Context, Goals, Method, Role, motion, paper


def rollout_steps(cfg) -> int:
    """The planner's model rollout-steps per goal (random shooting's budget unit)."""
    mod = paper if cfg.plan.space == PlanSpace.cs0 else motion
    return mod.rollout_steps(cfg.plan, cfg.babble.samples)


def propose(ctx: Context, g: Goals, name: str) -> dict:
    return (paper if ctx.cfg.plan.space == PlanSpace.cs0 else motion).propose(ctx, g, name)


METHOD = Method("plan", propose, role=Role.planner, label="the planner (plan)", defaults=("plan",))
