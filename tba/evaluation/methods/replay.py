"""Method `replay`: the goal episode's own recorded motion, replayed (the ceiling: it made the goal)."""

from __future__ import annotations

import numpy as np

from tba.evaluation.methods import Context, Goals, Method


def propose(ctx: Context, g: Goals, name: str) -> dict:
    B = len(g.goal_joints)
    return {"samples": g.goal_joints, "loss": np.full(B, np.nan), "steps": np.zeros(B, np.int64),
            "seconds": np.zeros(B)}


METHOD = Method("replay", propose, uses_model=False, uses_goal_motion=True, label="the goal's own motion replayed",
                defaults=("replay",))
