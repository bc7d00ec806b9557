"""Candidate motions as the methods draw them: babbling-style motions (random shooting, the
simulator oracle, the motion planner's CEM), their seeds, and nearest rows in feature space."""

from __future__ import annotations

import numpy as np

from tba.sim.trajectory import quintic


def candidate_seeds(goal_seed: int, tool_index: int, episodes: np.ndarray) -> np.ndarray:
    """(B, 4) one generator seed per goal for its babbling-style candidates (shooting, oracle, CEM)."""
    return np.array([[goal_seed, 7, tool_index, int(e)] for e in episodes])


def babbling_motions(babble, initial: np.ndarray, n: int, rng: np.random.Generator) -> np.ndarray:
    """(n, T, J) joint samples (rad) of n motions drawn as babbling draws them: from `initial`
    along quintic legs through babble.random_poses poses uniform in [pose_low, pose_high],
    sampled every babble.sample_period_s (the servo's set-points at the sample times)."""
    return through_poses(babble, initial, babbling_poses(babble, n, rng))


def babbling_poses(babble, n: int, rng: np.random.Generator) -> np.ndarray:
    """(n, P, J) the via-poses (rad) of n babbling-style motions: uniform in [pose_low, pose_high]."""
    low, high = np.array(babble.pose_low, float), np.array(babble.pose_high, float)
    return rng.uniform(low, high, size=(n, babble.random_poses, len(low)))


def through_poses(babble, initial: np.ndarray, poses: np.ndarray) -> np.ndarray:
    """(n, T, J) joint samples (rad) of the motions from `initial` ((J,), or (n, J): one per
    motion) along quintic legs through poses (n, P, J), sampled as babbling samples them."""
    n, P, J = poses.shape
    T = babble.samples
    start = np.broadcast_to(np.asarray(initial, float), (n, J))[:, None]  # (n, 1, J)
    points = np.concatenate([start, poses], axis=1)  # (n, P + 1, J)
    t = np.arange(T) * babble.sample_period_s
    phase = np.clip(t / ((T - 1) * babble.sample_period_s / P), 0.0, P)  # (T,) legs done
    leg = np.minimum(phase.astype(int), P - 1)
    blend = quintic(phase - leg)[None, :, None]  # (1, T, 1)
    return (points[:, leg] + blend * (points[:, leg + 1] - points[:, leg])).astype(np.float32)  # q_a + b(s)(q_b - q_a)


def nearest(candidates: np.ndarray, goals: np.ndarray, k: int = 1, among: np.ndarray | None = None) -> np.ndarray:
    """(B, k) indices of the k candidate rows (M, F) nearest each goal row (B, F) in Euclidean
    distance; `among` (B, M) bool restricts each goal's choice (a row with none allowed uses all)."""
    d = ((goals[:, None, :] - candidates[None, :, :]) ** 2).sum(-1)  # (B, M)
    if among is not None:
        ok = among.any(1, keepdims=True)
        d = np.where(among | ~ok, d, np.inf)
    return np.argsort(d, axis=1, kind="stable")[:, :k]
