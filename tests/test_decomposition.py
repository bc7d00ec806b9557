"""The split of the body's error into tool, motion and rest (tba/model/decomposition.py)."""

from __future__ import annotations

import numpy as np
import pytest

from tba.model import decomposition


def _planted(seed: int = 0, tools: int = 3, motions: int = 60, dim: int = 40, tool_scale: float = 1.0,
             motion_scale: float = 2.0, noise: float = 0.5):
    """Rows r[t, k] = a_t + b_k + noise with the effects centred, and their planted energies."""
    rng = np.random.default_rng(seed)
    a = rng.normal(0, tool_scale, (tools, dim))
    a -= a.mean(0)
    b = rng.normal(0, motion_scale, (motions, dim))
    b -= b.mean(0)
    e = rng.normal(0, noise, (tools, motions, dim))
    e -= e.mean(0, keepdims=True) + e.mean(1, keepdims=True) - e.mean((0, 1), keepdims=True)
    r = a[:, None] + b[None] + e  # (K, M, D)
    total = (r ** 2).sum()
    planted = {"tool": motions * (a ** 2).sum() / total, "motion": tools * (b ** 2).sum() / total,
               "rest": (e ** 2).sum() / total}
    tool = np.repeat(np.array(["bare", "I", "T"][:tools]), motions)
    motion = np.tile(np.arange(motions), tools)
    return r.reshape(tools * motions, dim), tool, motion, planted


def test_planted_tool_and_motion_effects_are_recovered_and_the_shares_add_up():
    r, tool, motion, planted = _planted()
    s = decomposition.shares(r.reshape(len(r), 8, 5), tool, motion)  # (N, steps, features) rows flatten
    for part, share in planted.items():
        assert s[f"{part}_share"] == pytest.approx(share, abs=1e-9)
    assert s["mean_share"] == pytest.approx(0.0, abs=1e-9)
    assert sum(s[f"{p}_share"] for p in decomposition.PARTS) == pytest.approx(1.0)
    assert 0.1 < s["tool_share"] < s["motion_share"]  # the planted sizes, ordered


def test_a_tool_offset_shows_as_that_tools_own_share_and_no_effect_gives_none():
    rng = np.random.default_rng(1)
    r = rng.normal(0, 0.1, (3 * 30, 20))
    tool = np.repeat(np.array(["bare", "I", "T"]), 30)
    motion = np.tile(np.arange(30), 3)
    plain = decomposition.shares(r, tool, motion)
    for part in decomposition.PARTS:  # noise alone: every share at its chance level
        assert plain[f"{part}_share"] == pytest.approx(plain[f"{part}_share_chance"], abs=0.03), part
    r[tool == "T"] += 1.0  # every T sequence errs alike
    s = decomposition.shares(r, tool, motion)
    assert s["tool_share.T"] > 0.95 and s["tool_share.bare"] < 0.5
    assert s["tool_share"] + s["mean_share"] > 0.9


def test_only_motions_every_tool_has_enter_the_grid():
    r, tool, motion, _ = _planted(motions=10)
    drop = (tool == "I") & (motion == 3)  # motion 3 lacks its I sequence
    s = decomposition.shares(r[~drop], tool[~drop], motion[~drop])
    assert s["motions"] == 9
    full = decomposition.grid(r, tool, motion)[0]
    assert np.array_equal(decomposition.grid(r[~drop], tool[~drop], motion[~drop])[0], np.delete(full, 3, axis=1))
    assert decomposition.shares(r[tool == "I"], tool[tool == "I"], motion[tool == "I"]) == {}  # one tool: no split
