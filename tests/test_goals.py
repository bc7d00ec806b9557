"""Goal sets (tba/sim/goals.py) and the eval/plan config checks."""

from __future__ import annotations

import numpy as np
import pytest

from tba.config import ConfigError
from tba.sim import dataset, goals
from tba.stages import babble as babble_stage
from tba.validate import validate


def _babble(cfg):
    return babble_stage.run(cfg, quiet=True).arrays


def test_goals_are_moved_episodes_of_their_own_seed_taken_from_every_pose(make_cfg):
    cfg = make_cfg("tool=T", "eval.goals_per_tool=6", "eval.min_displacement_px=1.0")
    arrays, idx = goals.goal_episodes(cfg, _babble)
    assert len(idx) == 6 and len(set(idx)) == 6
    assert np.all(dataset.displacement_px(arrays)[idx] >= 1.0)
    assert set(arrays["pose_index"][idx]) == {0, 1}
    # not the training babbling: other motions than the same config's own data set
    train = _babble(cfg)
    assert not np.isin(arrays["waypoints"][:, 1:], train["waypoints"][:, 1:]).any()


def test_an_object_offset_moves_every_goal_start(make_cfg):
    base = goals.goal_config(make_cfg("tool=T"), 2)
    moved = goals.goal_config(make_cfg("tool=T", "eval.object_offset=[0.0,0.05]"), 2)
    a, b = (_babble(c)["object_pos"][:, 0, :2] for c in (base, moved))
    assert np.allclose(b - a, [0.0, 0.05], atol=2e-3)  # the object settles a little


def test_an_empty_goal_set_is_an_error_naming_the_key(make_cfg, monkeypatch):
    monkeypatch.setattr(goals, "MAX_DOUBLINGS", 1)  # the message, not how long it babbled before giving up
    cfg = make_cfg("tool=bare", "eval.goals_per_tool=2", "eval.min_displacement_px=500")
    with pytest.raises(ConfigError, match="eval.min_displacement_px=500"):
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
