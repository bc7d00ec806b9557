"""Paper-scale babbling (slow: `make test-slow`): the object moves in a useful share."""

from __future__ import annotations

import numpy as np
import pytest

from tba.sim import babble

pytestmark = pytest.mark.slow


@pytest.mark.parametrize("tool", ["bare", "I", "T"])
def test_paper_scale_babbling_touches_and_moves_the_object_often(make_cfg, tool):
    cfg = make_cfg(f"tool={tool}", "scale=paper", "babble.workers=0")
    data = babble.simulate(cfg)
    assert data["images"].shape == (150, 30, 24, 32)
    touched = data["contact"].any(axis=1)
    shift = np.linalg.norm(data["object_px"][:, -1] - data["object_px"][:, 0], axis=-1)
    for pose in (0, 1):
        sel = data["pose_index"] == pose
        assert touched[sel].mean() > 0.5, f"pose {pose}: contact in {touched[sel].mean():.0%}"
        assert (shift[sel] >= 1).mean() > 0.4, f"pose {pose}: moved in {(shift[sel] >= 1).mean():.0%}"
    assert (data["object_pos"][:, -1, 2] > 0).mean() > 0.95  # pushed objects stay on the desk
