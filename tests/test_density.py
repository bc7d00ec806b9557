"""The motion-density probe (tba/bench/density.py) on the real simulator at tiny scale."""

from __future__ import annotations

import numpy as np
import pytest

from tba.bench import density
from tba.config import ConfigError
from tba.sim import babble as sim_babble


def test_the_probe_replays_each_goal_and_an_unperturbed_motion_lands_where_it_did(make_cfg):
    # the paper's 30 samples: tiny's 10 follow the continuous reference too loosely to replay a push
    cfg = make_cfg("tool=T", "eval.goals_per_tool=3", "eval.min_displacement_px=1.0", "babble.samples=30")
    r = density.measure(cfg, [0.0, 0.4], [4, 40], None, np.random.default_rng(0))
    assert r["goals"] == 3
    # rebuilt from its via-poses and executed through its samples as a plan is, each goal motion
    # lands where babbling left the object (0.01-0.07 px at paper scale); a push that slides along
    # the tool's edge can end farther (0.59 px for one of these three), a wrong motion pixels off
    assert np.median(r["replay"]) < 0.1 and np.all(r["replay"] < 1.0), r["replay"]
    assert np.all(r["sigma"][0.0] == 0.0) and np.all(r["stays"] >= 1.0)
    (d_few, _), (d_many, _) = r["amount"][4], r["amount"][40]
    assert np.all(d_many <= d_few) and np.all(d_many > 0)  # the first 4 motions are among the 40


def test_the_nearest_motion_is_the_goals_own_when_training_holds_it_and_keeps_to_its_pose(make_cfg):
    points, pose, _ = sim_babble.plan(density.training_config(make_cfg("tool=T"), 12))
    via = points[:, 1:]
    near, dist = density.nearest_motion(via[:4], pose[:4], via, pose)
    assert np.array_equal(near, np.arange(4)) and np.all(dist == 0)
    other = 1 - pose[:4]  # the same motions claimed from the other pose: the nearest is one of that pose
    near, dist = density.nearest_motion(via[:4], other, via, pose)
    assert np.all(pose[near] == other) and np.all(dist > 0)


def test_goals_from_untrained_initial_poses_are_refused_naming_the_key(make_cfg):
    cfg = make_cfg("tool=T", "eval.initial_poses=[[-0.3,1.2,0.0]]")
    with pytest.raises(ConfigError, match="eval.initial_poses"):
        density.measure(cfg, [0.0], [4], None, np.random.default_rng(0))


def test_the_gp_recovers_the_outcomes_of_the_motions_it_learnt_and_plans_every_goal(make_cfg):
    cfg = make_cfg("tool=T")
    tc = density.training_config(cfg, 12)
    points, pose, xy = sim_babble.plan(tc)
    arrays = sim_babble.simulate(tc)
    px = arrays["object_px"]
    goal = {"pose": pose, "via": points[:, 1:], "xy": xy, "start": points[:, 0], "base": px[:, -1],
            "start_px": px[:, 0], "goal_px": px[:, -1]}
    r = density.gp_figures(cfg, tc, goal, 12, 32, None, np.random.default_rng(0), (0.0, 1.0))
    moved = np.linalg.norm(px[:, -1] - px[:, 0], axis=1)
    assert np.median(r["fidelity"]) < 0.25 * max(np.median(moved), 1.0), (r["fidelity"], moved)
    assert set(r["plan"]) == {0.0, 1.0} and all(e.shape == (12,) for e in r["plan"].values())
    # the motion it picks among 32 random ones, executed, ends nearer the goal than doing nothing
    # (seed 0: median 3.4 px against 9.8 for the object staying where it started)
    assert np.median(r["plan"][0.0]) < np.median(moved), (r["plan"][0.0], moved)
