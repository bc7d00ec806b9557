"""The planted-push world (tba/bench/planted_push.py): a disc moves only where the hand
pushes it, its feature units carry its position, and the bench scores a recipe's forward
model against "the disc stays" on held-out moved discs."""

from __future__ import annotations

import numpy as np
import pytest

from tba.bench import planted_push as pp
from tests.conftest import compose_config


def _hand(w):
    """The hand's path, recomputed from the joints in the teacher (the world's kinematics)."""
    q = w["teacher"][..., pp.FEATURES:]
    a, rho = 1.2 * np.pi * (q[..., 0] - 0.5), 0.25 + 0.5 * q[..., 1]
    return np.stack([0.5 + rho * np.sin(a) + 0.1 * (q[..., 2] - 0.5), 0.1 + rho * np.cos(a)], -1)


def test_the_disc_moves_only_where_the_hand_overlaps_it_and_ends_each_step_outside_it():
    w = pp.world(200, 20, seed=3)
    disc, hand = w["disc"], _hand(w)
    assert (np.linalg.norm(disc - hand, axis=-1) >= pp.RADIUS - 1e-5).all()  # pushed out to the rim
    step = np.linalg.norm(np.diff(disc, axis=1), axis=-1)  # (n, T - 1)
    near = np.linalg.norm(disc[:, :-1] - hand[:, 1:], axis=-1) < pp.RADIUS  # the hand reached it
    assert (step[~near] < 1e-9).all() and (step[near] > 0).all()
    moved = np.linalg.norm(disc[:, -1] - disc[:, 0], axis=-1) * pp.PX >= 2
    assert 0.3 < moved.mean() < 0.7  # pushes are common, as with the tools, but not universal
    # the disc's two feature units are its position, as spatial features' object keypoint
    np.testing.assert_allclose(w["teacher"][..., :2], 0.1 + 0.8 * np.clip(disc, 0, 1), atol=1e-6)


def test_the_bench_scores_a_recipe_against_the_disc_staying_on_held_out_pushes():
    cfg = compose_config("scale=tiny", "mtrnn.body_epochs=30", "mtrnn.recognition_epochs=20", "mtrnn.select_every=10")
    held = pp.world(40, 12, seed=5)
    r = pp.score(cfg.mtrnn, pp.world(30, 12, seed=4), held)
    disc = held["disc"]
    shift = np.linalg.norm(disc[:, -1] - disc[:, 0], axis=-1) * pp.PX
    assert r["moved"] == (shift >= 2).sum() and r["stays_px"] == np.median(shift[shift >= 2])
    assert r["final_px"] > 0 and r["ratio"] == r["final_px"] / r["stays_px"]


@pytest.mark.slow
def test_a_body_with_cs0_at_zero_places_held_out_pushes_past_the_disc_staying_and_the_default_does_not():
    # the bench's own quick scale (1,500 epochs, 150 training motions): measured 0.65x "it stays"
    # for mtrnn=zero_cs0 against 1.90x for the default (docs/method.md, "A planted push")
    train, held = pp.world(150, 20, seed=1), pp.world(100, 20, seed=1001)
    ratio = {name: pp.score(compose_config("scale=quick", "seed=1", f"mtrnn={name}").mtrnn, train, held)["ratio"]
             for name in ("default", "zero_cs0")}
    assert ratio["zero_cs0"] < 0.8 and ratio["default"] > 1.0, ratio
