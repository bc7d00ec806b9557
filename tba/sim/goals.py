"""Goal sets: episodes babbled with their own seed, kept when the object moved.

A goal is a babbling episode of the evaluated tool, drawn with `eval.goal_seed` (never a
training seed) by the training data's protocol, object starts included, optionally from
other initial poses (`eval.initial_poses`) and with every object start shifted by
`eval.object_offset` (the paper's Fig. 22). Its first frame is the start, its last frame
the goal image; the episode's own motion is the replay baseline.
"""

from __future__ import annotations

from typing import Callable

import numpy as np

from tba.config import ConfigError
from tba.sim import dataset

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


def kept(arrays: dict, min_px: float, n: int) -> np.ndarray:
    """Indices of `n` episodes whose object moved at least `min_px` pixels, taken from the
    initial poses in turn (episode 0 of each pose, then episode 1, ...)."""
    pose = arrays["pose_index"]
    rank = np.empty(len(pose), np.int64)  # each episode's index within its pose
    for p in np.unique(pose):
        rank[pose == p] = np.arange(np.sum(pose == p))
    order = np.lexsort((pose, rank))
    return order[dataset.displacement_px(arrays)[order] >= min_px][:n]


def goal_episodes(cfg, babble: Callable[[object], dict]) -> tuple[dict, np.ndarray]:
    """(arrays, indices of the goal episodes in them) for cfg.tool; `babble(config) -> arrays`
    babbles a config (the babble stage's run, so goal sets are cached and tracked like any
    data set). Babbles more episodes, doubling, until eval.goals_per_tool are kept."""
    e = cfg.eval
    poses = len(e.initial_poses) or len(cfg.babble.initial_poses)
    per_pose = -(-e.goals_per_tool // poses)  # ceil
    for _ in range(MAX_DOUBLINGS + 1):
        arrays = babble(goal_config(cfg, per_pose))
        idx = kept(arrays, e.min_displacement_px, e.goals_per_tool)
        if len(idx) == e.goals_per_tool:
            return arrays, idx
        per_pose *= 2
    if not len(idx):
        raise ConfigError(f"no goal for tool '{cfg.tool.name}': none of {len(arrays['joints'])} episodes moved the "
                          f"object eval.min_displacement_px={e.min_displacement_px} px; lower it")
    return arrays, idx  # fewer goals than asked: the caller reports how many
