"""The report's claims table (tba/report/claims.py) on planted numbers: each claim holds or
fails by the criterion docs/method.md states for it."""

from __future__ import annotations

import pandas as pd
import pytest

from tba.report.claims import PAPER_PB_VARIANCE, claims


def _fig16_numbers(distances: dict[str, float], rho_variances: dict[str, float]) -> pd.DataFrame:
    """Three seeds of the same numbers, 1 % apart (a paired test over seeds needs more than one)."""
    rows = [{"figure": "fig15_16", "quantity": f"centroid_distance.{min(a, b)}.{max(a, b)}", "features": "dnn",
             "seed": s, "value": d * (1 + 0.01 * s)} for (a, b), d in ((k.split("-"), v) for k, v in distances.items())
            for s in range(3)]
    rows += [{"figure": "fig15_16", "quantity": f"variance.{t}", "features": "dnn", "seed": s, "value": v}
             for t, v in rho_variances.items() for s in range(3)]
    return pd.DataFrame(rows)


@pytest.mark.parametrize("bare_i, bare_t, holds", [(0.29, 0.41, "yes"), (0.41, 0.29, "no")])
def test_the_bare_hand_claim_asks_for_its_nearest_trained_tool_whatever_the_i_t_distance(bare_i, bare_t, holds):
    # I-T (0.1) is the closest pair in both cases: only bare-I against bare-T decides
    nums = _fig16_numbers({"bare-I": bare_i, "bare-T": bare_t, "I-T": 0.1}, {})
    row = claims(nums).set_index("claim").loc["the bare hand's PB is nearest I's among the trained tools"]
    assert row.holds == holds


@pytest.mark.parametrize("swap, holds", [((), "yes"), (("bare", "L"), "no")])
def test_the_variance_order_is_kept_at_spearman_0_7(swap, holds):
    variances = dict(PAPER_PB_VARIANCE)
    if swap:  # ranks 1 and 4 exchanged: rho 0.68, which the 0.5 this replaced let pass
        a, b = swap
        variances[a], variances[b] = variances[b], variances[a]
    row = claims(_fig16_numbers({}, variances)).set_index("claim").loc["the tools' PB variances rank as the paper's"]
    assert row.holds == holds
