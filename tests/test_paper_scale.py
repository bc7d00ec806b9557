"""Paper-scale babbling (slow: `make test-slow`): the data carry the tool signal."""

from __future__ import annotations

import pytest

from tba.sim import babble, dataset, signal

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def babbled(tmp_path_factory):
    """tool -> (config, arrays) of paper-scale babbling, for bare, I and T."""
    from tests.conftest import compose_config

    out = {}
    for tool in ("bare", "I", "T"):
        cfg = compose_config(f"tool={tool}", "scale=paper", "babble.workers=0",
                             f"paths.cache={tmp_path_factory.mktemp('cache')}")
        out[tool] = cfg, babble.simulate(cfg)
    return out


@pytest.mark.parametrize("tool", ["bare", "I", "T"])
def test_paper_scale_babbling_moves_the_object_and_the_purposeful_selection_selects(babbled, tool):
    cfg, data = babbled[tool]
    assert data["images"].shape == (150, 30, 24, 32)
    touched = data["contact"].any(axis=1)
    moved = dataset.displacement_px(data) >= 1
    assert touched.mean() > 0.4 and moved.mean() > 0.3, (touched.mean(), moved.mean())
    kept = dataset.purposeful(data, cfg.babble.select_min_px).mean()
    assert 0.4 <= kept <= 0.8, f"babble.select=contact keeps {kept:.0%}"
    assert (data["object_pos"][:, -1, 2] > 0).mean() > 0.95  # pushed objects stay on the desk


def test_paper_scale_tools_change_the_outcome_of_identical_motions(babbled):
    data = {t: arrays for t, (_, arrays) in babbled.items()}
    assert signal.paired(data["I"], data["T"])
    assert signal.outcome_differs(data["I"], data["T"]) >= 0.3
    assert signal.outcome_differs(data["bare"], data["T"]) >= 0.3
    assert signal.outcome_differs(data["bare"], data["I"]) >= 0.3
    # and the camera sees the tool: identical motions' images differ between tools (seed 0: mean
    # squared difference 0.0037 bare-I, 0.0055 bare-T, 0.0034 I-T), most where the tool differs
    # most from a bare hand (T's crossbar against I's stick)
    msd = {(a, b): signal.image_msd(data[a], data[b]) for a, b in (("bare", "I"), ("bare", "T"), ("I", "T"))}
    assert min(msd.values()) > 1e-3 and msd["bare", "T"] > msd["bare", "I"], msd
