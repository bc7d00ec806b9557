"""Babbling trajectories: fifth-order (minimum-jerk) legs between random poses."""

from __future__ import annotations

import numpy as np


def quintic(s: np.ndarray) -> np.ndarray:
    """Blend 0 -> 1 over s in [0, 1] with zero velocity and acceleration at both ends.

    b(s) = 10 s^3 - 15 s^4 + 6 s^5, so b(0)=0, b(1)=1, b'(0)=b'(1)=b''(0)=b''(1)=0.
    """
    s = np.clip(s, 0.0, 1.0)
    return s**3 * (10.0 - 15.0 * s + 6.0 * s**2)


def waypoints(initial: np.ndarray, low: np.ndarray, high: np.ndarray, n_random: int,
              rng: np.random.Generator) -> np.ndarray:
    """(n_random + 1, J): the initial pose, then n_random poses uniform in [low, high]."""
    random = rng.uniform(low, high, size=(n_random, len(initial)))
    return np.vstack([np.asarray(initial, float)[None], random])


def reference(points: np.ndarray, t: np.ndarray, duration: float) -> np.ndarray:
    """Joint set-points (len(t), J) along the legs points[0] -> points[1] -> ...

    Each of the len(points) - 1 legs lasts duration / (len(points) - 1); before 0 and after
    `duration` the arm rests at the first and last pose.
    """
    legs = len(points) - 1
    leg_t = duration / legs
    phase = np.clip(np.asarray(t, float) / leg_t, 0.0, legs)
    leg = np.minimum(phase.astype(int), legs - 1)  # (T,)
    blend = quintic(phase - leg)[:, None]  # (T, 1)
    return points[leg] + blend * (points[leg + 1] - points[leg])  # q = q_a + b(s) (q_b - q_a)
