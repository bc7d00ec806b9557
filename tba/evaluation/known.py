"""What the trained model knows, as the methods use it: the PB training rows' motions, their
final frames' features and Cs(0), each tool's PB, where training left Cs(0) and PB, and each
tool's babbled motions as the simulator recorded them."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Optional

import numpy as np
import torch

from tba.evaluation import motions
from tba.features import extractor as fx
from tba.model import pb_phases, pb_space
from tba.model import plan as planner


@dataclass
class Known:
    first_joints: np.ndarray  # (M, J) start pose of each training row
    final_features: np.ndarray  # (M, F) its last frame's features
    first_features: np.ndarray  # (M, F) its first frame's
    row_pb: np.ndarray  # (M, pb) the PB it was fitted with
    joints: np.ndarray  # (M, T, J) its recorded joints (rad)
    cs0: np.ndarray  # (M, slow)
    motion: np.ndarray  # (M,) its motion (babbling index: rows of several tools share one)
    pb: dict  # tool -> (pb,) PB a goal of that tool starts from (its centroid)
    pb_by_motion: dict  # tool -> {motion: (pb,)} the PB that tool's sequence of that motion has
    prior: planner.Prior  # where training left Cs(0) and PB
    # tool -> the motions its PB was fitted or recognised on, as babbled: {"via" (N, P, J) rad
    # via-poses, "initial" (N, J) rad start pose, "start_px" / "final_px" (N, 2) the object's
    # recorded first and last pixel (labels: only methods that declare uses_labels read them),
    # "pb" (N, pb) each one's PB}
    babbled: dict


def babbled_motions(arrays: dict, seq: np.ndarray, pb: np.ndarray) -> dict:
    """Known.babbled's entry of sequences `seq` of one tool's babbling arrays, with PB (N, pb)."""
    w = arrays["waypoints"][seq]  # (N, P + 1, J) the start pose, then the via-poses
    px = arrays["object_px"][seq]
    return {"via": w[:, 1:], "initial": w[:, 0], "start_px": px[:, 0], "final_px": px[:, -1],
            "pb": np.asarray(pb, np.float32)}


def joint_range(cfg) -> np.ndarray:
    """(J, 2) the moving joints' ranges (rad): how joints are normalised into the model."""
    return np.array([list(j.range) for j in cfg.scene.arm.joints if j.moving], np.float32)


def training_rows(tr) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(row indices, recorded joints (M, T, J), final frames (M, H, W), first frames (M, H, W))
    of the PB training rows of a tools result `tr`."""
    train = np.flatnonzero(tr.role == "train")
    pick = lambda k, i: tr.data[str(tr.tool[i])].arrays[k][int(tr.seq[i])]  # noqa: E731
    frames = lambda t: np.stack([pick("images", i)[t] for i in train])  # noqa: E731
    return train, np.stack([pick("joints", i) for i in train]), frames(-1), frames(0)


def known(tr, prior_weight: float, recognised: dict, new_data: dict) -> Known:
    """What a tools result `tr` knows. A trained tool starts from its PB training centroid, an
    unseen one from its recognised centroid, a tool the tools stage never saw from
    `recognised[tool]` (tba.model.recognition.tool_pb), and its babbling arrays `new_data[tool]`
    are its babbled motions."""
    train, joints, finals, firsts = training_rows(tr)
    pb, by_motion, babbled = {}, {}, {}
    for t in dict.fromkeys(tr.tool):
        use = pb_space.start_rows(tr.tool, tr.role, t)
        pb[t] = tr.pb[use].mean(0)
        by_motion[t] = {int(k): v for k, v in zip(tr.seq[use], tr.pb[use])}
        babbled[t] = babbled_motions(tr.data[t].arrays, tr.seq[use], tr.pb[use])
    pb.update(recognised)
    for t, arrays in new_data.items():
        n = len(arrays["joints"])
        babbled[t] = babbled_motions(arrays, np.arange(n), np.repeat(recognised[t][None], n, 0))
    prior = planner.Prior.of(torch.from_numpy(tr.cs0[train]).float(), torch.from_numpy(tr.pb[train]).float(),
                             prior_weight)
    ex = tr.body.features.extractor
    return Known(joints[:, 0], fx.extract(ex, finals), fx.extract(ex, firsts), tr.pb[train], joints, tr.cs0[train],
                 tr.seq[train], pb, by_motion, prior, babbled)


def nearest_training(kn: Known, goal_f: np.ndarray, start_joints: np.ndarray, k: int = 1) -> np.ndarray:
    """(B, k) the training rows whose final features are nearest each goal's, among those that
    start where the goal does (within 0.01 rad) when any do."""
    same_pose = np.abs(start_joints[:, None, :] - kn.first_joints[None, :, :]).max(-1) < 1e-2  # (B, M)
    return motions.nearest(kn.final_features, goal_f, k, same_pose)


def distinct_motions(kn: Known, ranked: np.ndarray, k: int) -> np.ndarray:
    """(B, k) of each goal's ranked training rows (B, M), the first row of each of its k first
    distinct motions (several tools' rows share a motion, and so its Cs(0)); repeated at the
    end when there are fewer than k."""
    out = np.empty((len(ranked), k), np.int64)
    for g, rows in enumerate(ranked):
        _, first = np.unique(kn.motion[rows], return_index=True)
        pick = rows[np.sort(first)][:k]
        out[g] = np.concatenate([pick, np.repeat(pick[-1:], k - len(pick))])
    return out


def restart_points(kn: Known, tool: str, goal_f: np.ndarray, start_joints: np.ndarray,
                   k: int) -> tuple[np.ndarray, np.ndarray]:
    """Each goal's k restarts: (cs0 (k, B, slow), pb (k, B, pb)). Restart i starts from the i-th
    nearest distinct training motion's Cs(0) and from the PB the goal's tool has on that motion
    where it has one (else the tool's centroid): distinct motions, spread over the tool's PB."""
    rows = distinct_motions(kn, nearest_training(kn, goal_f, start_joints, len(kn.motion)), k)  # (B, k)
    own = kn.pb_by_motion.get(tool, {})
    pb = np.stack([[own.get(int(kn.motion[r]), kn.pb[tool]) for r in g] for g in rows])  # (B, k, pb)
    return kn.cs0[rows.T], pb.transpose(1, 0, 2)


def with_new_tools(cfg, tr, names: list[str], babble: Optional[Callable[[str], dict]] = None) -> Known:
    """What the model knows about tools `names`: those the tools stage never saw (a user's own
    YAML tool) get their PB recognised, like an unseen tool's, on their babbling (`babble(name)`
    -> its arrays, babbled with the training seed), each sequence at its motion's Cs(0) on the
    trained tools."""
    new = [t for t in names if t not in set(tr.tool)]
    data = {t: babble(t) for t in new}
    recognised = {t: pb_phases.new_tool_pb(cfg, tr.model, tr.body.features.extractor, data[t], t, tr.seq, tr.cs0,
                                           tr.role) for t in new}
    return known(tr, cfg.plan.prior, recognised, data)
