"""Planning restarts (tba/evaluation/known.py): distinct motions, spread over the tool's PB."""

from __future__ import annotations

import numpy as np
import torch

from tba.model import plan as planner
from tba.evaluation import known as generate


def _known() -> generate.Known:
    # 7 training rows of 3 tools; rows 0-2 are one motion (every tool babbled it), 3-4 another
    motion = np.array([0, 0, 0, 1, 1, 2, 3])
    final = np.arange(7, dtype=np.float32)[:, None] * np.ones((1, 4), np.float32)  # row i's features: i
    cs0 = np.stack([np.full(2, m, np.float32) for m in motion])  # one Cs(0) per motion
    pb_T = {0: np.array([0.1, 0.0]), 1: np.array([0.2, 0.0]), 3: np.array([0.4, 0.0])}
    return generate.Known(first_joints=np.zeros((7, 3)), final_features=final, first_features=0 * final,
                          row_pb=np.zeros((7, 2)), joints=np.zeros((7, 5, 3)), cs0=cs0,
                          motion=motion, pb={"T": np.array([9.0, 9.0])}, pb_by_motion={"T": pb_T},
                          prior=planner.Prior.of(torch.zeros(7, 2), torch.zeros(7, 2), 0.0), babbled={})


def test_restarts_start_from_distinct_motions_and_the_tools_pb_on_each():
    kn = _known()
    goal = np.zeros((1, 4), np.float32)  # nearest rows in order 0, 1, 2, ... 6
    cs0, pb = generate.restart_points(kn, "T", goal, np.zeros((1, 3)), 3)
    assert cs0.shape == (3, 1, 2) and pb.shape == (3, 1, 2)
    assert cs0[:, 0, 0].tolist() == [0, 1, 2]  # motions 0, 1, 2, not rows 0, 1, 2 (all motion 0)
    # the tool's own PB on that motion where it has one (motions 0, 1), else its centroid (motion 2)
    assert pb[:, 0, 0].tolist() == [0.1, 0.2, 9.0]


def test_fewer_distinct_motions_than_restarts_repeat_the_last():
    kn = _known()
    ranked = np.array([[0, 1, 2, 3, 4]])  # two motions among these rows
    assert generate.distinct_motions(kn, ranked, 4).tolist() == [[0, 3, 3, 3]]
