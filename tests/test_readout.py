"""The pixel readout (tba/features/readout.py) on planted positions."""

from __future__ import annotations

import numpy as np

from tba.features import readout


def _frames(n: int, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """Features that are a smooth nonlinear function of a planted object position (u, v) in a
    32 x 24 image: 25 Gaussian bumps, as an image feature responds to where the object is."""
    px = rng.uniform([0, 0], [32, 24], size=(n, 2))
    centres = np.stack(np.meshgrid(np.linspace(0, 32, 5), np.linspace(0, 24, 5)), -1).reshape(-1, 2)
    feats = np.exp(-((px[:, None] - centres[None]) ** 2).sum(-1) / (2 * 6.0 ** 2))  # (n, 25)
    return feats + 0.002 * rng.standard_normal(feats.shape), px


def test_the_readout_recovers_planted_positions_on_frames_it_never_saw():
    rng = np.random.default_rng(0)
    train_f, train_px = _frames(4000, rng)
    test_f, test_px = _frames(300, rng)
    err = np.linalg.norm(readout.predict(readout.fit(train_f, train_px), test_f) - test_px, axis=1)
    usual = np.linalg.norm(train_px.mean(0) - test_px, axis=1)
    assert np.median(err) < 0.5 and np.median(err) < 0.1 * np.median(usual), (np.median(err), np.median(usual))
    # positions that the features do not carry (shuffled) are read no better than the usual place
    shuffled = readout.fit(train_f, rng.permutation(train_px))
    err = np.linalg.norm(readout.predict(shuffled, test_f) - test_px, axis=1)
    assert np.median(err) > 0.8 * np.median(usual)


def test_the_readout_keeps_the_leading_shape_of_its_input():
    rng = np.random.default_rng(1)
    f, px = _frames(500, rng)
    r = readout.fit(f, px)
    assert readout.predict(r, f[:12].reshape(3, 4, 25)).shape == (3, 4, 2)
    assert np.allclose(readout.predict(r, f[:12].reshape(3, 4, 25)).reshape(12, 2), readout.predict(r, f[:12]))
