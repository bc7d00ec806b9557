"""The body model as a forward model: trained by the body stage's own code on a small real
babbling set, it predicts held-out motions (joints given, features closed loop) better than
the mean training sequence and better than itself with Cs(0) at the training mean, and no
worse than the paper's training (`mtrnn=paper`); EIPL's noisy teacher forcing
(`mtrnn=eipl`), a body whose slow context starts at zero (`mtrnn.zero_cs0`) or at an encoded first
frame (`mtrnn=cs0_encoder`), one with the object loss (`mtrnn=object`) and an LSTM with PB
(`mtrnn=lstm`) train through the same stage, and the LSTM's PB is fitted and recognised by the tools stage."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from tba import pipeline

# features that carry the arm (20 epochs), and enough motions for a held-out score
SMALL = ("stage=body", "babble.sequences_per_pose=15", "split.heldout_fraction=0.2", "features.eval_tools=[]",
         "features.adam.epochs=20", "mtrnn.body_epochs=1000", "mtrnn.select_every=250", "mtrnn.recognition_epochs=300")


@pytest.fixture(scope="module")
def cache(tmp_path_factory):
    return tmp_path_factory.mktemp("body") / "cache"


RECIPES = {"default": (), "paper": ("mtrnn=paper",), "eipl": ("mtrnn=eipl",), "zero_cs0": ("mtrnn.zero_cs0=true",),
           "object": ("mtrnn=object",), "cs0_encoder": ("mtrnn=cs0_encoder",), "lstm": ("mtrnn=lstm",)}


@pytest.fixture(scope="module")
def bodies(cache, tracking_uri):
    """bodies(recipe) -> the body stage's result for that recipe of RECIPES, trained on first use
    (the default suite trains two; the recipes' own tests are slow)."""
    import functools

    from tests.conftest import compose_config

    common = ("scale=tiny", "babble.workers=1", f"paths.cache={cache}", f"tracking.uri={tracking_uri}", *SMALL)
    return functools.cache(lambda name: pipeline.run("body", compose_config(*common, *RECIPES[name]), quiet=True))


def test_the_body_predicts_held_out_motions_from_their_joints(bodies):
    m = bodies("default").metrics
    mean, at_mean = m["body.fidelity.baseline.mean_sequence_mse"], m["body.fidelity.cs0_mean.feature_mse"]
    assert m["body.fidelity.feature_mse"] < 0.6 * mean, (m["body.fidelity.feature_mse"], mean)
    assert m["body.fidelity.feature_mse"] < at_mean, (m["body.fidelity.feature_mse"], at_mean)


def test_the_papers_training_is_no_better_a_forward_model_than_the_default(bodies):
    # At paper scale the paper's training misses held-out motions by 0.94x the mean sequence's
    # error and the default by 0.48x (docs/method.md); at this size the two come out close, so
    # only their order is checked: the default's training choices
    # (closed-loop features, joint weight, selection) must not make the forward model worse.
    m, default = bodies("paper").metrics, bodies("default").metrics
    assert m["body.fidelity.feature_mse"] >= default["body.fidelity.feature_mse"], (
        m["body.fidelity.feature_mse"], default["body.fidelity.feature_mse"])
    assert m["body.fidelity.feature_mse"] < m["body.fidelity.baseline.mean_sequence_mse"]  # it still learnt


def test_model_selection_keeps_the_best_scored_epoch(bodies):
    m = bodies("default").metrics
    assert m["body.selected_epoch"] % 250 == 0 and 250 <= m["body.selected_epoch"] <= 1000
    assert m["body.sequences.validation"] >= 1 and "body.selected_epoch" not in bodies("paper").metrics


@pytest.mark.slow  # a recipe's own body: ~8 s each beyond the two the default suite trains
def test_eipls_noisy_teacher_forcing_trains_a_forward_model_through_the_body_stage(bodies):
    # trained fully teacher-forced on noisy inputs, used closed loop on the features: it must
    # still predict held-out motions better than their mean sequence, and be its own body
    m, default = bodies("eipl").metrics, bodies("default").metrics
    assert m["body.fidelity.feature_mse"] < m["body.fidelity.baseline.mean_sequence_mse"], m
    assert m["body.fidelity.feature_mse"] != default["body.fidelity.feature_mse"]


@pytest.mark.slow  # a recipe's own body: ~8 s each beyond the two the default suite trains
def test_a_body_with_zero_cs0_stores_none_and_its_forward_model_needs_none(bodies):
    body = bodies("zero_cs0")
    m = body.metrics
    assert not body.cs0.any()  # nothing was learnt into Cs(0)
    # recognised Cs(0) and Cs(0) at the training mean are the same (ignored) state
    assert m["body.fidelity.feature_mse"] == m["body.fidelity.cs0_mean.feature_mse"]
    assert m["body.fidelity.feature_mse"] != bodies("default").metrics["body.fidelity.feature_mse"]


@pytest.mark.slow  # a recipe's own body: ~8 s each beyond the two the default suite trains
def test_the_object_loss_trains_a_body_of_its_own_through_the_body_stage(bodies):
    # the object's position the features imply weighted in the loss: a different body, which
    # still predicts held-out motions better than their mean sequence
    m, default = bodies("object").metrics, bodies("default").metrics
    assert m["body.fidelity.feature_mse"] < m["body.fidelity.baseline.mean_sequence_mse"], m
    assert m["body.fidelity.final_px"] != default["body.fidelity.final_px"]


@pytest.mark.slow  # a recipe's own body: ~8 s each beyond the two the default suite trains
def test_a_body_with_a_cs0_encoder_learns_the_encoder_and_no_per_sequence_cs0(bodies):
    body = bodies("cs0_encoder")
    m = body.metrics
    assert not body.cs0.any() and body.model.E.abs().max() > 0  # the start state is learnt as E, not stored
    assert m["body.fidelity.feature_mse"] == m["body.fidelity.cs0_mean.feature_mse"]
    assert m["body.fidelity.feature_mse"] < m["body.fidelity.baseline.mean_sequence_mse"], m
    assert m["body.fidelity.feature_mse"] != bodies("zero_cs0").metrics["body.fidelity.feature_mse"]


@pytest.mark.slow
def test_an_lstm_body_learns_a_forward_model_through_the_body_stage_with_no_cs0(bodies):
    body = bodies("lstm")
    m = body.metrics
    assert body.model.sizes.cell == "lstm" and not body.cs0.any()  # no slow context: nothing per sequence
    assert m["body.fidelity.feature_mse"] == m["body.fidelity.cs0_mean.feature_mse"]
    assert m["body.fidelity.feature_mse"] < m["body.fidelity.baseline.mean_sequence_mse"], m


@pytest.mark.slow
def test_the_tools_stage_fits_and_recognises_pb_on_an_lstm_body_leaving_it_frozen(bodies, cache, tracking_uri):
    lstm_body = bodies("lstm")
    from tests.conftest import compose_config

    cfg = compose_config("scale=tiny", "babble.workers=1", f"paths.cache={cache}", f"tracking.uri={tracking_uri}",
                         *SMALL[1:], "stage=tools", "mtrnn=lstm", "mtrnn.pb_epochs=300")
    before = {k: v.detach().clone() for k, v in lstm_body.model.named_parameters() if k != "V"}
    tools = pipeline.run("tools", cfg, quiet=True)
    model = tools.body.model
    assert all(torch.equal(v, dict(model.named_parameters())[k]) for k, v in before.items())  # only V and PB learnt
    assert model.V.abs().max() > 0 and set(tools.tool) >= {"bare", "I", "T", "L"}
    assert np.isfinite(tools.pb).all() and np.ptp(tools.pb, axis=0).max() > 0  # PB differs between sequences
