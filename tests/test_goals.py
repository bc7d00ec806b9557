"""Goal sets (tba/sim/goals.py) and the eval/plan config checks."""

from __future__ import annotations

import numpy as np
import pytest

from tba import pipeline
from tba.config import ConfigError
from tba.sim import dataset, goals, physics, visibility
from tba.sim.scene import compile_scene
from tba.validate import validate


def _babble(cfg):
    return pipeline.run("babble", cfg, quiet=True).arrays


def test_goals_are_moved_episodes_of_their_own_seed_taken_from_every_pose(make_cfg):
    cfg = make_cfg("tool=T", "eval.goals_per_tool=6", "eval.min_displacement_px=1.0")
    arrays, idx, _ = goals.goal_episodes(cfg, _babble)
    assert len(idx) == 6 and len(set(idx)) == 6
    assert np.all(dataset.displacement_px(arrays)[idx] >= 1.0)
    assert set(arrays["pose_index"][idx]) == {0, 1}
    # not the training babbling: other motions than the same config's own data set
    train = _babble(cfg)
    assert not np.isin(arrays["waypoints"][:, 1:], train["waypoints"][:, 1:]).any()


def _pushed_out(cfg):
    """The real babbling of cfg, with the first episode that moved pushed out of the frame."""
    def babble(c):
        a = dict(_babble(c))
        moved = np.flatnonzero(dataset.displacement_px(a) >= c.eval.min_displacement_px)
        a["object_px"] = a["object_px"].copy()
        a["object_px"][moved[0], -1, 0] = c.scene.camera.width + 2.0  # 2 px beyond the right edge
        babble.pushed = moved[0]
        return a

    return babble


def test_a_goal_whose_object_ends_out_of_view_is_left_out_and_counted_unless_every_goal_is_kept(make_cfg):
    cfg = make_cfg("tool=T", "eval.goals_per_tool=4", "eval.min_displacement_px=1.0")
    babble = _pushed_out(cfg)
    arrays, idx, left_out = goals.goal_episodes(cfg, babble)
    assert babble.pushed not in idx and left_out["end_outside"] >= 1
    cam, margin = cfg.scene.camera, visibility.margin_px(cfg)
    assert margin == pytest.approx(100 * cfg.scene.object.radius / 2.73, rel=0.05)  # the object's radius in px
    assert visibility.in_frame(arrays["object_px"][idx, -1], cam.width, cam.height, margin).all()
    keep_all = make_cfg("tool=T", "eval.goals_per_tool=4", "eval.min_displacement_px=1.0", "eval.visible_margin_px=-1")
    _, idx_all, left_all = goals.goal_episodes(keep_all, _pushed_out(keep_all))
    assert babble.pushed in idx_all and left_all["end_outside"] == 0


def test_passed_over_episodes_count_under_their_first_reason_up_to_the_last_goal_taken():
    pose = np.array([0, 1, 0, 1, 0, 1])  # taking order: 0, 1, 2, 3, 4, 5
    reasons = {r: np.zeros(6, bool) for r in visibility.REASONS}
    reasons["still"][[0, 5]] = True
    reasons["end_outside"][[1, 2]] = True
    reasons["end_hidden"][2] = True  # counted once, as out of view
    idx, counts = goals.kept(reasons, pose, 2)
    assert list(idx) == [3, 4]
    assert counts == {"still": 1, "start_outside": 0, "end_outside": 2, "end_hidden": 0}  # episode 5 never reached


def test_the_seen_share_is_measured_on_the_recorded_scene_and_falls_when_the_arm_covers_the_object(make_cfg):
    cfg = make_cfg("tool=T", "babble.workers=1")
    a = dict(_babble(cfg))
    sim = physics.make_sim(compile_scene(cfg.scene, cfg.tool), cfg.scene)
    seen = visibility.seen_fraction(cfg, a, np.arange(len(a["joints"])))
    # the state it poses is the recorded one: the same frame renders again (but for an edge
    # pixel or two: the data set stores the state in float32)
    d = sim.data
    d.qpos[sim.moving_qpos], d.qpos[sim.fixed_qpos] = a["joints"][0, -1], sim.fixed_value
    d.qpos[sim.object_qpos:sim.object_qpos + 7] = np.r_[a["object_pos"][0, -1], a["object_quat"][0, -1]]
    physics.mujoco.mj_forward(sim.model, d)
    assert np.sum(np.abs(physics.render_gray(sim).astype(int) - a["images"][0, -1]) > 2) <= 3
    assert seen.max() > 0.99
    # the object moved under the hand: most of it is hidden from the camera above
    covered = {k: v.copy() for k, v in a.items()}
    covered["object_pos"][0, -1, :2] = d.geom_xpos[sim.model.geom("hand").id][:2]
    assert visibility.seen_fraction(cfg, covered, np.array([0]))[0] < 0.5


def test_an_object_offset_moves_every_goal_start(make_cfg):
    base = goals.goal_config(make_cfg("tool=T"), 2)
    moved = goals.goal_config(make_cfg("tool=T", "eval.object_offset=[0.0,0.05]"), 2)
    a, b = (_babble(c)["object_pos"][:, 0, :2] for c in (base, moved))
    assert np.allclose(b - a, [0.0, 0.05], atol=2e-3)  # the object settles a little


def test_an_empty_goal_set_is_an_error_naming_the_key(make_cfg, monkeypatch):
    monkeypatch.setattr(goals, "MAX_DOUBLINGS", 1)  # the message, not how long it babbled before giving up
    cfg = make_cfg("tool=bare", "eval.goals_per_tool=2", "eval.min_displacement_px=500")
    with pytest.raises(ConfigError, match=r"eval.min_displacement_px=500(\.0)? px and stayed in view \(still \d+\)"):
        goals.goal_episodes(cfg, _babble)


@pytest.mark.parametrize("overrides,message", [
    (["eval.goal_seed=0", "seed=0"], "eval.goal_seed=0 equals seed=0"),
    (["eval.object_offset=[0.1]"], "eval.object_offset"),
    (["eval.initial_poses=[[0.0,1.0]]"], "eval.initial_poses\\[0\\]"),
    (["eval.tools=[bare,spoon]"], "unknown tool 'spoon'"),
    (["plan.optimise=[W]"], "plan.optimise"),
    (["plan.loss_steps=40"], "plan.loss_steps=40"),
    (["eval.goals_per_tool=0"], "eval.goals_per_tool"),
])
def test_bad_eval_and_plan_settings_are_refused_naming_the_key(make_cfg, overrides, message):
    with pytest.raises(ConfigError, match=message):
        validate(make_cfg(*overrides))


def test_each_seed_scores_its_own_goal_set_unless_one_is_chosen(make_cfg):
    seeds = [make_cfg(f"seed={s}").eval.goal_seed for s in (0, 1, 2)]
    assert seeds == [1_000_003, 1_000_004, 1_000_005]  # seed 0's goal set is the one it always had
    assert make_cfg("seed=1", "eval.goal_seed=1000003").eval.goal_seed == 1_000_003
    a, b = (goals.goal_config(make_cfg(f"seed={s}"), 2) for s in (0, 1))
    assert a.seed != b.seed and a.seed != 0 and b.seed != 1  # other episodes, never the training ones
