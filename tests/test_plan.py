"""The goal-image planner (tba/model/plan.py) on a small random MTRNN with planted goals."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from tba.model import plan as planner
from tba.model.mtrnn import MTRNN, Sizes

SIZES = Sizes(io=6, joints=2, fast=10, slow=4, pb=2, tau_io=2.0, tau_fast=5.0, tau_slow=10.0)
STEPS = 12


def _model_and_goals(b: int = 16):
    """A random model with active PB weights, start frames, and goals that a planted
    (cs0, pb) reaches: the final predicted features (the first 4 IO units) of its rollout."""
    gen = torch.Generator().manual_seed(0)
    model = MTRNN(SIZES, gen)
    with torch.no_grad():
        model.V.normal_(0.0, 1.0, generator=gen)
    start = torch.rand(b, SIZES.io, generator=gen)
    cs0 = 2 * torch.randn(b, SIZES.slow, generator=gen)
    pb = torch.randn(b, SIZES.pb, generator=gen)
    with torch.no_grad():
        goal = model(start[:, None], cs0, pb, 1.0, STEPS)[:, -1, :4]
    return model, start, goal


def test_planning_lowers_the_goal_loss_and_leaves_every_weight_unchanged():
    model, start, goal = _model_and_goals()
    before = {k: v.detach().numpy().tobytes() for k, v in model.named_parameters()}
    zeros = (torch.zeros(1, len(start), SIZES.slow), torch.zeros(1, len(start), SIZES.pb))
    unplanned = planner.plan(model, start, goal, STEPS, 0, 0.05, *zeros)
    planned = planner.plan(model, start, goal, STEPS, 300, 0.05, *zeros)
    assert planned.loss.mean() < 0.2 * unplanned.loss.mean(), (planned.loss.mean(), unplanned.loss.mean())
    for k, v in model.named_parameters():
        # planning differentiates through the model: no gradient may land on, or step, a weight
        assert v.grad is None and v.detach().numpy().tobytes() == before[k], k
    # the planned rollout is the model's own closed loop from the start frame
    with torch.no_grad():
        again = model(start[:, None], planned.cs0, planned.pb, 1.0, STEPS)
    assert torch.allclose(again, planned.prediction)
    assert planned.rollout_steps == 1 * STEPS * (2 * 300 + 1)


def test_restarts_keep_the_best_restart_of_each_goal():
    model, start, goal = _model_and_goals(8)
    gen = torch.Generator().manual_seed(5)
    inits = (2 * torch.randn(3, 8, SIZES.slow, generator=gen), torch.randn(3, 8, SIZES.pb, generator=gen))
    together = planner.plan(model, start, goal, STEPS, 40, 0.05, *inits)
    alone = [planner.plan(model, start, goal, STEPS, 40, 0.05, inits[0][k:k + 1], inits[1][k:k + 1]).loss
             for k in range(3)]
    alone = torch.stack(alone)  # (K, B)
    assert torch.allclose(together.loss, alone.min(0).values, rtol=1e-4, atol=1e-7)
    assert torch.equal(together.restart, alone.argmin(0))


def test_only_what_is_named_is_optimised():
    model, start, goal = _model_and_goals(4)
    zeros = (torch.zeros(1, 4, SIZES.slow), torch.zeros(1, 4, SIZES.pb))
    pb_only = planner.plan(model, start, goal, STEPS, 20, 0.05, *zeros, optimise=("pb",))
    assert torch.equal(pb_only.cs0, zeros[0][0]) and not torch.equal(pb_only.pb, zeros[1][0])


BAD = {  # one wrong input each, and what its error must say
    "goal": ({"goal": torch.zeros(4, 7)}, "goal features have shape"),
    "start": ({"start": torch.zeros(4, SIZES.io - 1)}, "start frames have shape"),
    "restarts": ({"pb_init": torch.zeros(2, 4, SIZES.pb)}, "restarts"),
    "loss_steps": ({"loss_steps": 13}, "loss_steps=13"),
    "optimise": ({"optimise": ("W",)}, "not \\['W'\\]"),
}


@pytest.mark.parametrize("what", list(BAD))
def test_mismatched_inputs_are_refused_naming_what_is_wrong(what):
    model, start, goal = _model_and_goals(4)
    args = dict(start=start, goal=goal, cs0_init=torch.zeros(1, 4, SIZES.slow), pb_init=torch.zeros(1, 4, SIZES.pb),
                loss_steps=1, optimise=("cs0", "pb"))
    overrides, message = BAD[what]
    args.update(overrides)
    with pytest.raises(ValueError, match=message):
        planner.plan(model, args["start"], args["goal"], STEPS, 1, 0.05, args["cs0_init"], args["pb_init"],
                     args["loss_steps"], args["optimise"])


def test_following_the_models_own_joints_reproduces_its_closed_loop():
    model, start, goal = _model_and_goals(6)
    gen = torch.Generator().manual_seed(3)
    cs0, pb = torch.randn(6, SIZES.slow, generator=gen), torch.randn(6, SIZES.pb, generator=gen)
    with torch.no_grad():
        closed = model(start[:, None], cs0, pb, 1.0, STEPS)  # (6, STEPS, io)
        joints = torch.cat([start[:, None, 4:], closed[:, :, 4:]], dim=1)  # (6, STEPS + 1, 2): the rollout's joints
        followed = planner.follow(model, start, joints, cs0, pb)
    assert torch.allclose(followed, closed, atol=1e-6)


def test_random_shooting_keeps_the_candidate_that_reaches_the_goal():
    model, start, goal = _model_and_goals(3)
    gen = torch.Generator().manual_seed(4)
    cs0, pb = torch.zeros(3, SIZES.slow), torch.zeros(3, SIZES.pb)
    candidates = torch.rand(3, 20, STEPS + 1, 2, generator=gen)
    candidates[:, :, 0] = start[:, None, 4:]
    with torch.no_grad():  # each goal: the final features candidate 7 (goal 0), 12, 3 leads to
        planted = [7, 12, 3]
        goal = torch.stack([planner.follow(model, start[g:g + 1], candidates[g, k:k + 1], cs0[:1], pb[:1])[0, -1, :4]
                            for g, k in enumerate(planted)])
    best, loss = planner.shoot(model, start, goal, candidates, cs0, pb, chunk=16)
    assert best.tolist() == planted and (loss < 1e-10).all()


def test_a_nan_in_a_goal_is_refused():
    model, start, goal = _model_and_goals(2)
    goal[1, 0] = float("nan")
    with pytest.raises(ValueError, match="NaN"):
        planner.plan(model, start, goal, STEPS, 2, 0.05, torch.zeros(1, 2, SIZES.slow), torch.zeros(1, 2, SIZES.pb))


def test_the_prior_keeps_a_planned_cs0_within_the_training_range():
    """A goal reachable only from a Cs(0) far outside what training produced: free search goes
    there, the prior holds the plan within the training values' range."""
    model, start, _ = _model_and_goals(8)
    gen = torch.Generator().manual_seed(9)
    trained_cs0 = 0.3 * torch.randn(200, SIZES.slow, generator=gen)  # what training left
    far = 4.0 + torch.rand(8, SIZES.slow, generator=gen)  # the goals' Cs(0), > 10 sd away
    with torch.no_grad():
        goal = model(start[:, None], far, torch.zeros(8, SIZES.pb), 1.0, STEPS)[:, -1, :4]
    zeros = (torch.zeros(1, 8, SIZES.slow), torch.zeros(1, 8, SIZES.pb))
    prior = planner.Prior.of(trained_cs0, torch.zeros(200, SIZES.pb), weight=1.0)
    free = planner.plan(model, start, goal, STEPS, 300, 0.05, *zeros, optimise=("cs0",))
    held = planner.plan(model, start, goal, STEPS, 300, 0.05, *zeros, optimise=("cs0",), prior=prior)
    lo, hi = trained_cs0.min(0).values, trained_cs0.max(0).values
    inside = lambda c: ((c >= lo) & (c <= hi)).float().mean().item()  # noqa: E731
    assert inside(held.cs0) > 0.9, inside(held.cs0)
    assert inside(free.cs0) < 0.5, inside(free.cs0)


def test_cem_over_the_motion_finds_a_planted_motion_better_than_its_first_random_draw():
    model, start, _ = _model_and_goals(6)
    rng = np.random.default_rng(0)
    low, high = np.zeros((2, 2)), np.ones((2, 2))  # two via-poses of the 2 joints

    def motions(poses):  # (R, P, J) -> (R, STEPS + 1, J): hold each via-pose for half the steps
        return np.repeat(poses, [STEPS // 2 + 1, STEPS // 2], axis=1).astype(np.float32)

    planted = rng.uniform(low, high, size=(6, 2, 2))
    cs0, pb = torch.zeros(6, SIZES.slow), torch.zeros(6, SIZES.pb)
    start = start.clone()
    start[:, 4:] = torch.from_numpy(planted[:, 0]).float()  # the motion's first sample is the start's joints
    with torch.no_grad():
        goal = planner.follow(model, start, torch.from_numpy(motions(planted)), cs0, pb)[:, -1, :4]
    _, first, _ = planner.cem(model, start, goal, motions, low, high, cs0, pb, 32, 1, 4, np.random.default_rng(1))
    _, loss, steps = planner.cem(model, start, goal, motions, low, high, cs0, pb, 32, 6, 4, np.random.default_rng(1))
    assert (loss <= first).all() and np.median(loss) < 0.2 * np.median(first), (loss, first)
    assert steps == 6 * 32 * STEPS


def test_replanning_from_an_observed_prefix_follows_the_world_where_one_plan_does_not():
    # planted drift: the world's first frames come from another (cs0, pb) than the one the
    # goal's rollout needs. One plan sees only the goal; re-planning also sees those frames
    gen = torch.Generator().manual_seed(1)
    model = MTRNN(SIZES, gen)
    with torch.no_grad():
        model.V.normal_(0.0, 1.0, generator=gen)
    b = 16
    start = torch.rand(b, SIZES.io, generator=gen)
    planted = [(2 * torch.randn(b, SIZES.slow, generator=gen), torch.randn(b, SIZES.pb, generator=gen))
               for _ in range(2)]
    with torch.no_grad():
        aimed, drifted = (model(start[:, None], c, p, 1.0, STEPS) for c, p in planted)  # (b, STEPS, io)
    goal = aimed[:, -1, :4]
    observed = torch.cat([start[:, None], drifted[:, :6]], dim=1)  # frames 0 .. 6, as the world went
    zeros = torch.zeros(b, SIZES.slow), torch.zeros(b, SIZES.pb)
    once = planner.plan(model, start, goal, STEPS, 200, 0.05, zeros[0][None], zeros[1][None])
    pred, _, _, loss = planner.plan_from_prefix(model, start, goal, observed, STEPS, 200, 0.05, *zeros)
    prefix_err = lambda p: ((p[:, :6] - drifted[:, :6]) ** 2).mean().item()  # noqa: E731
    assert prefix_err(pred) < 0.5 * prefix_err(once.prediction), (prefix_err(pred), prefix_err(once.prediction))
    # ... and still plans towards the goal from there: its goal loss far below where it started
    start_loss = planner.goal_loss(model(start[:, None], *zeros, 1.0, STEPS), goal, 1).detach()
    assert loss.mean() < 0.5 * start_loss.mean()
    with pytest.raises(ValueError, match="re-planning needs"):
        planner.plan_from_prefix(model, start, goal, observed[:, :1], STEPS, 1, 0.05, *zeros)
