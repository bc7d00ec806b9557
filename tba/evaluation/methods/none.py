"""Method `none`: no motion, the arm held at its start pose (what leaving the object alone scores)."""

from __future__ import annotations

import numpy as np

from tba.evaluation.methods import Context, Goals, Method, Role


def propose(ctx: Context, g: Goals, name: str) -> dict:
    B = len(g.start_joints)
    return {"samples": np.repeat(g.start_joints[:, None], ctx.cfg.babble.samples, 1), "loss": np.full(B, np.nan),
            "steps": np.zeros(B, np.int64), "seconds": np.zeros(B)}


METHOD = Method("none", propose, uses_model=False, role=Role.baseline, label="no motion", defaults=("none",))
