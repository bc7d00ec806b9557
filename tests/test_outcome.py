"""The learned outcome model (tba/model/outcome.py) on a planted world."""

from __future__ import annotations

import numpy as np

from tba import pipeline
from tba.model import outcome


def _world(n: int, rng: np.random.Generator):
    """n motions (T=5, J=2) of two tools (PB -1 / +1): the tool pushes feature 0 by its PB times
    where joint 0 ends; feature 1 follows joint 1 at step 2 whatever the tool; feature 2 stays."""
    q = rng.uniform(0, 1, (n, 5, 2)).astype(np.float32)
    pb = np.where(rng.uniform(size=(n, 1)) < 0.5, -1.0, 1.0).astype(np.float32)
    f0 = rng.uniform(0, 1, (n, 3)).astype(np.float32)
    final = f0 + np.stack([pb[:, 0] * q[:, -1, 0], 0.5 * q[:, 2, 1], np.zeros(n)], 1).astype(np.float32)
    return q, f0, pb, final


def test_the_outcome_model_learns_a_planted_push_and_tells_the_tools_apart_by_pb():
    rng = np.random.default_rng(0)
    q, f0, pb, final = _world(400, rng)
    model = outcome.fit(q[:300], f0[:300], pb[:300], final[:300], trees=50, seed=0)
    pred = outcome.predict(model, q[300:], f0[300:], pb[300:])
    stays = ((f0[300:] - final[300:]) ** 2).mean()
    assert ((pred - final[300:]) ** 2).mean() < 0.2 * stays
    # the other tool's PB on the same motions pushes feature 0 the other way
    other = outcome.predict(model, q[300:], f0[300:], -pb[300:])
    push = lambda f: (f[:, 0] - f0[300:, 0]) * pb[300:, 0]  # noqa: E731 (along the true tool's push)
    assert push(pred).mean() > 0.3 and push(other).mean() < -0.3
    # where nothing moves the feature, it predicts no change
    assert np.abs(pred[:, 2] - f0[300:, 2]).max() < 1e-5


def test_an_edit_to_the_outcome_model_moves_the_generate_key_only_where_an_outcome_method_runs(tmp_path, monkeypatch):

    from tests.conftest import compose_config, planted_edit

    cfgs = {m: compose_config("scale=tiny", "stage=generate", f"eval.methods=[plan,{m}]")
            for m in ("nearest", "outcome", "outcome_px")}
    before = {m: pipeline.key("generate", c) for m, c in cfgs.items()}
    planted_edit(tmp_path, monkeypatch, "tba.model.outcome")
    after = {m: pipeline.key("generate", c) for m, c in cfgs.items()}
    assert after["nearest"] == before["nearest"]
    assert after["outcome"] != before["outcome"] and after["outcome_px"] != before["outcome_px"]
