"""The forward-model ladder: its rungs learn what they should on planted data, its scores count
the motions they say, and its stages run on the tiny pipeline through the real code."""

from __future__ import annotations

import numpy as np
import pytest

from tba import pipeline
from tba.evaluation import ladder, rungs
from tba.sim.dataset import partition
from tba.stages import data
from tests.conftest import compose_config

T, J = 10, 3


def planted(n: int, seed: int) -> dict:
    """Babbling-shaped arrays whose object is pushed by a known function of the motion: it
    moves with the first two joints' travel from the start pose, (16, 12) px per unit of the
    normalised joints, so the joints alone tell where it ends."""
    rng = np.random.default_rng(seed)
    lo, hi = np.full(J, -1.0), np.full(J, 1.0)
    q0 = rng.uniform(-0.2, 0.2, (n, 1, J))
    via = rng.uniform(-0.9, 0.9, (n, 1, J))
    s = (3 * np.linspace(0, 1, T) ** 2 - 2 * np.linspace(0, 1, T) ** 3)[None, :, None]
    q = q0 + s * (via - q0)  # (n, T, J) rad
    start = np.stack([rng.uniform(10, 22, n), rng.uniform(8, 16, n)], -1)  # (n, 2) px
    travel = (q - q0) / (hi - lo)  # (n, T, J) in normalised units
    px = start[:, None] + travel[..., :2] * np.array([16.0, 12.0])
    return {"joints": q.astype(np.float32), "joint_range": np.stack([lo, hi], -1).astype(np.float32),
            "object_px": px.astype(np.float32), "images": np.zeros((n, T, 24, 32), np.uint8)}


def final_errors(pred: np.ndarray, held: dict) -> np.ndarray:
    return np.linalg.norm(pred - held["object_px"][:, -1], axis=-1)


def test_the_reference_network_learns_a_planted_push_that_stays_cannot():
    cfg = compose_config("scale=tiny", "ladder.epochs=400", "ladder.hidden=16")
    train, held = planted(60, 0), planted(40, 1)
    seqs = np.arange(60)
    stays = np.median(final_errors(rungs.stays(train, seqs, held, cfg), held))
    ref = np.median(final_errors(rungs.reference_net(train, seqs, held, cfg), held))
    assert stays > 4.0  # the object does move: "stays" is off by pixels
    assert ref < 0.3 * stays, (ref, stays)  # a trained network places it; an untrained one predicts "stays"


def test_the_nearest_rung_averages_the_nearest_motions_displacement():
    cfg = compose_config("scale=tiny", "ladder.k=1")
    train = planted(30, 0)
    held = {k: v[:5].copy() for k, v in train.items()}  # its own first motions, from other starts
    held["object_px"] = held["object_px"] + np.array([3.0, -2.0], np.float32)
    pred = rungs.nearest(train, np.arange(30), held, cfg)
    assert np.allclose(pred, held["object_px"][:, -1], atol=1e-4)  # k = 1 finds the very motion


def test_still_is_scored_on_motions_that_never_moved_the_object_and_moved_on_those_that_did():
    px = np.zeros((3, 4, 2), np.float32)
    px[1, :, 0] = [0, 2, 4, 5]  # moved 5 px
    px[2, :, 0] = [0, 3, 3, 0]  # pushed away and back: ends where it started, but was not still
    held = {"object_px": px + 10}
    pred = held["object_px"][:, -1] + np.array([[1.0, 0], [2.0, 0], [7.0, 0]])
    t = ladder.table({"T": {"stays": held["object_px"][:, 0], "x": pred}}, {"T": held}, {"T": np.ones(3, bool)},
                     moved_px=2.0, still_px=0.5)
    m = ladder.metrics(t)
    assert m["ladder.motions.moved.T"] == 1 and m["ladder.motions.still.T"] == 1
    assert m["ladder.x.still_px.T"] == pytest.approx(1.0)  # the still motion alone, not the one pushed and back
    assert m["ladder.x.moved_px.T"] == pytest.approx(2.0)
    assert m["ladder.x.moved_x_stays.T"] == pytest.approx(2.0 / 5.0)
    assert m["ladder.stays.still_px.T"] == 0.0 and m["ladder.stays.moved_x_stays.all"] == 1.0
    # a motion whose object the camera does not show is scored in neither set
    hidden = ladder.metrics(ladder.table({"T": {"stays": held["object_px"][:, 0], "x": pred}}, {"T": held},
                                         {"T": np.array([True, False, True])}, moved_px=2.0, still_px=0.5))
    assert hidden["ladder.motions.moved.T"] == 0 and hidden["ladder.motions.still.T"] == 1


def test_the_ladder_scores_every_rung_per_tool_on_another_seeds_motions(tiny_pipeline):
    cfg, tools = tiny_pipeline
    cfg = cfg.copy()
    cfg.ladder.tools = ["bare", "T", "L", "J"]  # J: a tool the tools stage never saw, its PB recognised here
    lad = pipeline.run("ladder", cfg, quiet=True)
    rungs = pipeline.load("rungs", cfg)
    for t in cfg.ladder.tools:
        for r in ladder.RUNGS:
            assert np.isfinite(lad.metrics[f"ladder.{r}.still_px.{t}"]) or lad.metrics[f"ladder.motions.still.{t}"] == 0
        assert set(lad.table[lad.table.tool == t].rung) == set(ladder.RUNGS)
        held = pipeline.load("babble", data.heldout_cfg(cfg, t)).arrays
        # the rungs learn from the split's training motions only ...
        own = pipeline.load("babble", data.tool_cfg(cfg, t, "ladder.tools")).arrays
        assert np.array_equal(rungs.train[t], partition(own, cfg.split)[0])
        # ... and are scored on motions of another seed: none of their via-poses is a training one
        assert not np.isin(held["waypoints"][:, 1:], own["waypoints"][:, 1:]).any()
    assert lad.metrics["ladder.stays.moved_x_stays.all"] == 1.0


def test_every_rung_is_described_and_computed_by_one_of_the_two_stages():
    assert set(rungs.IMAGE_FREE_RUNGS) == set(ladder.IMAGE_FREE)  # the rungs stage computes these ...
    assert set(ladder.IMAGE_FREE) | set(ladder.WITH_IMAGES) == set(ladder.RUNGS) == set(ladder.WHAT)  # ... ladder the rest


def test_the_forward_model_bench_climbs_chosen_rungs_by_the_ladders_code(tiny_pipeline):
    from tba.bench.forward_model import climb

    cfg, _ = tiny_pipeline
    m, seconds = climb(cfg, ["nearest", "readout"], ["bare", "T"])
    assert set(seconds) == {"nearest", "readout"} and m["ladder.stays.moved_x_stays.all"] == 1.0
    assert {f"ladder.{r}.still_px.T" for r in ("stays", "nearest", "readout")} <= set(m)
    assert not any(k.startswith("ladder.body.") for k in m)  # a rung not asked for is not climbed
