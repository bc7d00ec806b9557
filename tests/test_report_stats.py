"""The report's statistics (tba/report/intervals.py, goals.py, the claims' tests) on planted
numbers and on the committed report: intervals stay in range, "beats" needs a paired test,
"does not cluster" needs a positive control, and the report reads the store it is given."""

from __future__ import annotations

from pathlib import Path

import mlflow
import numpy as np
import pandas as pd
import pytest

from tba.model import pb
from tba.report import goals, intervals
from tba.report import runs as rr
from tba.report.claims import claims, summary

REPORT = Path(__file__).resolve().parents[1] / "reports" / "paper"


def test_a_rate_near_its_bound_gets_an_interval_inside_0_1_where_student_t_leaves_it():
    seeds = [0.88, 0.99, 1.0]  # the committed report's oracle at R = 4 px gave "87..103 %" this way
    m, lo, hi = intervals.over_seeds(seeds, intervals.bounds("oracle.success.all.r4"))
    assert 0 <= lo < m < hi <= 1
    _, t_lo, t_hi = intervals.over_seeds(seeds)  # the plain Student-t, for contrast
    assert t_hi > 1


def test_every_quantity_of_the_committed_report_declares_a_range_and_its_summary_respects_it():
    nums = pd.read_csv(REPORT / "numbers.csv")
    s = summary(nums)
    rng = s.quantity.map(intervals.bounds)  # raises KeyError on a quantity with no declared range
    assert ((s.lo >= rng.str[0]) | s.lo.isna()).all() and ((s.hi <= rng.str[1]) | s.hi.isna()).all()
    with pytest.raises(KeyError, match="RANGES"):
        intervals.bounds("a_quantity_nobody_declared")


def test_a_paired_test_over_seeds_sees_a_consistent_gap_that_the_means_alone_would_not_tell():
    a = pd.Series([1.0, 2.0, 3.0], index=[0, 1, 2])
    assert intervals.paired_over_seeds(a - 0.1 + np.array([0, 0.01, -0.01]), a) < 0.05  # small, consistent
    assert intervals.paired_over_seeds(a + np.array([-0.5, 0.6, -0.2]), a) > 0.5  # no consistent gap
    assert np.isnan(intervals.paired_over_seeds(a.iloc[:1], a))  # one seed: no test


def _fig13(silhouette: float, planted: float, seeds=(0, 1, 2)) -> pd.DataFrame:
    pairs = (("silhouette.trained", silhouette), ("silhouette.planted", planted))
    return pd.DataFrame([{"figure": "fig13", "quantity": q, "features": "dnn", "seed": s, "value": v}
                         for s in seeds for q, v in pairs])


@pytest.mark.parametrize("planted, holds", [(0.44, "yes"), (0.1, "n/a")])
def test_no_clusters_counts_only_when_the_planted_tool_effect_is_seen(planted, holds):
    row = claims(_fig13(0.01, planted)).set_index("figure").loc["fig13"]
    assert row.holds == holds and "planted" in row.test


def test_the_planted_control_separates_tools_that_the_measured_rows_do_not():
    rng = np.random.default_rng(0)
    values, labels = rng.normal(size=(300, 5)), np.repeat(["bare", "I", "T"], 100)  # no tool effect at all
    assert pb.silhouette(values, labels) < 0.05
    assert pb.planted_silhouette(values, labels) > 0.25 > pb.planted_silhouette(values, labels, sds=0.5)


def _goals(success: dict[str, np.ndarray]) -> pd.DataFrame:
    """A per-goal table: 40 motions (pose 0, in_pose i), one row per tool, planner only."""
    rows = [{"tool": t, "goal": i, "pose": 0, "in_pose": i, "method": "plan", "error_px": 1.0 if s[i] else 9.0}
            for t, s in success.items() for i in range(len(s))]
    return pd.DataFrame(rows)


def test_the_extractors_are_compared_on_the_same_goals_with_a_sign_flip_over_motions():
    rng = np.random.default_rng(1)
    base = rng.random(40) < 0.4
    better = base | (rng.random(40) < 0.5)  # the same goals and then some
    out = goals.extractors(_goals({"I": better, "T": better}), _goals({"I": base, "T": base}), 4.0)
    assert out["diff"] > 0.2 and out["p"] < 0.05 and out["diff_lo"] > 0
    same = goals.extractors(_goals({"I": base}), _goals({"I": base}), 4.0)
    assert same["diff"] == 0 and same["p"] == 1.0


def test_untrained_against_trained_leaves_out_the_bare_hand_and_resamples_motions():
    rng = np.random.default_rng(2)
    hit = rng.random(40) < 0.5
    table = _goals({"bare": np.ones(40, bool), "I": hit, "T": hit, "L": hit, "J": hit})
    out = goals.tool_groups(table, ("L", "J"), ("I", "T"), 4.0)
    assert out["diff"] == 0 and out["diff_lo"] == 0 == out["diff_hi"]  # the bare hand's perfect row is not "trained"


def test_a_report_reads_the_store_it_is_given_not_the_default_one(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # the default store would be ./mlflow.db here: empty
    uri = f"sqlite:///{tmp_path / 'elsewhere.db'}"
    client = mlflow.MlflowClient(uri)
    exp = client.create_experiment("tba", artifact_location=(tmp_path / "art").as_uri())
    run = client.create_run(exp, tags={"tba.experiment": "fig23", "tba.seed": "0"})
    client.set_terminated(run.info.run_id)
    df = rr.search(client, "tba")
    assert list(df.run_id) == [run.info.run_id] and list(df.seed) == [0]
