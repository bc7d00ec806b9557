"""The GP outcome model (tba/model/outcome_gp.py) on planted outcomes."""

from __future__ import annotations

import numpy as np

from tba.model import outcome_gp


def _planted(n: int, seed: int):
    """Motions (n, 2, 3) and object starts (n, 2) whose displacement is a smooth function of both."""
    rng = np.random.default_rng(seed)
    via = rng.uniform(-1.0, 1.0, size=(n, 2, 3))
    xy = rng.uniform(-0.05, 0.05, size=(n, 2))
    disp = np.stack([4 * np.sin(via[:, 0, 0] + via[:, 1, 1]) + 30 * xy[:, 0], 3 * via[:, 1, 2] ** 2 - 20 * xy[:, 1]], 1)
    return via, xy, disp


def test_the_gp_predicts_a_planted_smooth_outcome_of_unseen_motions_far_better_than_recall():
    via, xy, disp = _planted(150, 0)
    test_via, test_xy, test_disp = _planted(50, 1)
    model = outcome_gp.fit(via, outcome_gp.START_SCALE * xy, disp)
    err = np.linalg.norm(outcome_gp.predict(model, test_via, outcome_gp.START_SCALE * test_xy) - test_disp, axis=1)
    d = ((test_via[:, None] - via[None]) ** 2).sum((2, 3))  # the nearest training motion's outcome
    recall = np.linalg.norm(disp[d.argmin(1)] - test_disp, axis=1)
    spread = np.linalg.norm(test_disp - disp.mean(0), axis=1)  # the mean outcome
    assert np.median(err) < 0.5 * np.median(recall) and np.median(err) < 0.2 * np.median(spread), (
        np.median(err), np.median(recall), np.median(spread))


def test_where_no_motion_moved_the_object_the_gp_predicts_that_it_stays():
    via, xy, _ = _planted(40, 0)
    model = outcome_gp.fit(via, xy, np.zeros((40, 2)))
    assert np.abs(outcome_gp.predict(model, *_planted(10, 1)[:2])).max() < 1e-6


def test_weighing_the_posterior_variance_prefers_a_motion_the_model_knows_to_one_it_only_imagines():
    via, xy, _ = _planted(150, 0)
    disp = np.stack([4 * np.sin(3 * via[:, 0, 0]), 3 * np.cos(3 * via[:, 1, 1])], 1)  # varies within the range
    start = outcome_gp.START_SCALE * xy
    model = outcome_gp.fit(via, start, disp)
    # far outside the babbled range the posterior mean falls back to the mean outcome, which is
    # the target here: a perfect-looking candidate the model knows nothing about
    far = np.full((1, 2, 3), 6.0)
    cand = np.concatenate([far, via[:20]])
    starts = np.repeat(start[:1], 21, 0)
    target = disp.mean(0)
    picked, _, _ = outcome_gp.best(model, cand, starts, target)
    assert picked == 0
    picked, mu, miss = outcome_gp.best(model, cand, starts, target, std_weight=1.0)
    assert picked > 0 and miss == np.sum((mu - target) ** 2)
