"""Method `nearest`: the training motion whose final frame's features are nearest the goal
image's (among those from the goal's start pose), replayed as it was babbled."""

from __future__ import annotations

import numpy as np

from tba.evaluation import known as kn_
from tba.evaluation.methods import Context, Goals, Method, Role, timed


def propose(ctx: Context, g: Goals, name: str) -> dict:
    kn = ctx.known

    def pick() -> dict:
        near = kn_.nearest_training(kn, g.goal_f, g.start_joints)[:, 0]
        return {"samples": kn.joints[near], "row": near, "loss": ((kn.final_features[near] - g.goal_f) ** 2).mean(1),
                "steps": np.zeros(len(near), np.int64)}

    return timed(pick, len(g.x0))


METHOD = Method("nearest", propose, role=Role.baseline, label="the nearest training motion", defaults=("nearest",))
