"""The body model as a forward model: trained by the body stage's own code on a small real
babbling set, it predicts held-out motions (joints given, features closed loop) better than
the mean training sequence and better than itself with Cs(0) at the training mean; the
paper's training (`mtrnn=paper`) does not."""

from __future__ import annotations

import pytest

from tba.stages import body as body_stage

# features that carry the arm (20 epochs), and enough motions for a held-out score
SMALL = ("stage=body", "babble.sequences_per_pose=15", "split.heldout_fraction=0.2", "features.eval_tools=[]",
         "features.adam.epochs=20", "mtrnn.body_epochs=1500", "mtrnn.select_every=250", "mtrnn.recognition_epochs=300")


@pytest.fixture(scope="module")
def bodies(tmp_path_factory, tracking_uri):
    from tests.conftest import compose_config

    cache = tmp_path_factory.mktemp("body") / "cache"
    common = ("scale=tiny", "babble.workers=1", f"paths.cache={cache}", f"tracking.uri={tracking_uri}", *SMALL)
    return {name: body_stage.run(compose_config(*common, *extra), quiet=True).metrics
            for name, extra in (("default", ()), ("paper", ("mtrnn=paper",)))}


def test_the_body_predicts_held_out_motions_from_their_joints(bodies):
    m = bodies["default"]
    mean, at_mean = m["body.fidelity.baseline.mean_sequence_mse"], m["body.fidelity.cs0_mean.feature_mse"]
    assert m["body.fidelity.feature_mse"] < 0.6 * mean, (m["body.fidelity.feature_mse"], mean)
    assert m["body.fidelity.feature_mse"] < at_mean, (m["body.fidelity.feature_mse"], at_mean)


def test_the_papers_training_does_not_make_a_forward_model(bodies):
    m = bodies["paper"]
    fails = (m["body.fidelity.feature_mse"] >= 0.6 * m["body.fidelity.baseline.mean_sequence_mse"]
             or m["body.fidelity.feature_mse"] >= m["body.fidelity.cs0_mean.feature_mse"])
    assert fails, m
    assert m["body.fidelity.feature_mse"] > bodies["default"]["body.fidelity.feature_mse"]


def test_model_selection_keeps_the_best_scored_epoch(bodies):
    m = bodies["default"]
    assert m["body.selected_epoch"] % 250 == 0 and 250 <= m["body.selected_epoch"] <= 1500
    assert m["body.sequences.validation"] >= 1 and "body.selected_epoch" not in bodies["paper"]
