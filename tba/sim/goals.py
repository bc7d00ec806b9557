"""Goal sets: episodes babbled with their own seed, kept when the object moved and the
camera sees it.

A goal is a babbling episode of the evaluated tool, drawn with `eval.goal_seed` (never a
training seed) by the training data's protocol, object starts included, optionally from
other initial poses (`eval.initial_poses`) and with every object start shifted by
`eval.object_offset` (the paper's Fig. 22). Its first frame is the start, its last frame
the goal image; the episode's own motion is the replay baseline. An episode whose object
starts or ends outside the visible area, or ends hidden under the arm or a tool, is no goal
(tba/sim/visibility.py): its goal image does not show where the object went.
"""

from __future__ import annotations

from typing import Callable

import numpy as np

from tba.config import ConfigError
from tba.sim import visibility

MAX_DOUBLINGS = 4  # babble at most 16x the first guess before giving up


def goal_config(cfg, sequences_per_pose: int):
    """The babbling config of `cfg.tool`'s goal episodes."""
    c = cfg.copy()
    # babble with the goal seed; the copy's own (unused) goal seed becomes the training one,
    # so the two still differ where the config is validated
    c.seed, c.eval.goal_seed = cfg.eval.goal_seed, cfg.seed
    c.babble.sequences_per_pose = sequences_per_pose
    if len(cfg.eval.initial_poses):
        c.babble.initial_poses = [list(p) for p in cfg.eval.initial_poses]
    if cfg.eval.object_spread is not None:
        c.babble.object_spread = list(cfg.eval.object_spread)
    c.scene.object.pos = [cfg.scene.object.pos[0] + cfg.eval.object_offset[0],
                          cfg.scene.object.pos[1] + cfg.eval.object_offset[1], *cfg.scene.object.pos[2:]]
    return c


def kept(left_out: dict[str, np.ndarray], pose: np.ndarray, n: int) -> tuple[np.ndarray, dict[str, int]]:
    """(indices of `n` episodes for which no reason of `left_out` ({reason: (N,) bool}) holds,
    taken from the initial poses in turn: episode 0 of each pose, then episode 1, ...;
    {reason: episodes passed over for it}, each counted under its first reason, among the
    episodes up to the last one taken (all of them when fewer than n were found))."""
    rank = np.empty(len(pose), np.int64)  # each episode's index within its pose
    for p in np.unique(pose):
        rank[pose == p] = np.arange(np.sum(pose == p))
    order = np.lexsort((pose, rank))
    bad = np.stack([left_out[r] for r in visibility.REASONS])[:, order]  # (reasons, N) in taking order
    ok = ~bad.any(0)
    taken = order[ok][:n]
    upto = np.flatnonzero(ok)[n - 1] + 1 if ok.sum() >= n else len(order)
    first = np.where(bad[:, :upto].any(0), bad[:, :upto].argmax(0), -1)  # each passed-over episode's first reason
    return taken, {r: int(np.sum(first == i)) for i, r in enumerate(visibility.REASONS)}


def goal_episodes(cfg, babble: Callable[[object], dict]) -> tuple[dict, np.ndarray, dict[str, int]]:
    """(arrays, indices of the goal episodes in them, {reason: episodes left out for it}) for
    cfg.tool; `babble(config) -> arrays` babbles a config (the babble stage's run, so goal sets
    are cached and tracked like any data set). Babbles more episodes, doubling, until
    eval.goals_per_tool are kept."""
    e = cfg.eval
    poses = len(e.initial_poses) or len(cfg.babble.initial_poses)
    per_pose = -(-e.goals_per_tool // poses)  # ceil
    for _ in range(MAX_DOUBLINGS + 1):
        gc = goal_config(cfg, per_pose)
        arrays = babble(gc)
        idx, left_out = kept(visibility.reasons(gc, arrays, e.min_displacement_px), arrays["pose_index"],
                             e.goals_per_tool)
        if len(idx) == e.goals_per_tool:
            return arrays, idx, left_out
        per_pose *= 2
    if not len(idx):
        why = ", ".join(f"{r} {k}" for r, k in left_out.items() if k)
        raise ConfigError(f"no goal for tool '{cfg.tool.name}': none of {len(arrays['joints'])} episodes moved the "
                          f"object eval.min_displacement_px={e.min_displacement_px} px and stayed in view ({why}); "
                          f"lower it, or keep goals out of view with eval.visible_margin_px=-1")
    return arrays, idx, left_out  # fewer goals than asked: the caller reports how many
