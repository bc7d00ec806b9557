"""The report's stage times (tba/report/runs.py, stage_times) on a planted run table: every
stage entry a seed's jobs used counts once, with the time of the run that computed it, also
when that run belongs to another job or to an earlier commit outside the report."""

from __future__ import annotations

import pandas as pd
import pytest

from tba.report import runs as rr
from tba.report.sections import times_section


def _run(run_id, stage, key, seconds, parent=None, hit=False, experiment=None, status="FINISHED"):
    return {"run_id": run_id, "tags.tba.stage": stage, "tags.tba.cache_key": key, "seconds": float(seconds),
            "cpu_seconds": 2.0 * seconds, "tags.mlflow.parentRunId": parent, "tags.tba.cache_hit": str(hit).lower(),
            "status": status, "start_time": pd.Timestamp("2026-12-17") + pd.Timedelta(seconds=len(run_id)),
            "seed": 0, "experiment": experiment, "features": "dnn"}


@pytest.fixture
def selection():
    runs = pd.DataFrame([
        # an earlier commit computed the babbling; nothing of the report's jobs did
        _run("old-babble", "babble", "b", 300),
        # job 1 (fig17): evaluate 100 s of its own over body (computed, 400 s) and a babble hit
        _run("ev", "evaluate", "e", 560, experiment="fig17"),
        _run("ev-body", "body", "y", 410, parent="ev"),
        _run("ev-body-babble", "babble", "b", 10, parent="ev-body", hit=True),
        _run("ev-killed", "generate", "g", 50, parent="ev", status="KILLED"),  # no finished run computed g
        # job 2 (fig13): a tools run over the same body, found in the cache
        _run("tl", "tools", "t", 90, experiment="fig13"),
        _run("tl-body", "body", "y", 5, parent="tl", hit=True),
        # ... and features found in the cache, which logs no run for the babbling under them: the
        # earlier run that computed them (over a babbling of its own) says what they cost
        _run("tl-features", "features", "f", 3, parent="tl", hit=True),
        _run("old-features", "features", "f", 200),
        _run("old-features-babble", "babble", "b2", 120, parent="old-features"),
    ])
    primary = runs[runs.experiment.notna()].reset_index(drop=True)
    return rr.Selection(primary, runs, [0], ["abc"], "paper")


def test_each_stage_entry_counts_once_with_the_time_of_the_run_that_computed_it(selection):
    times = rr.stage_times(selection)
    stages = times[times.stage != "job"].set_index("stage")
    # body once; g: no finished run computed it
    assert sorted(stages.index) == ["babble", "babble", "body", "evaluate", "features", "tools"]
    assert stages.loc["body", "seconds"] == pytest.approx(400)  # its own 410 s less the nested babble hit's 10
    assert stages.loc["evaluate", "seconds"] == pytest.approx(560 - 410 - 50)
    assert sorted(stages.loc["babble", "seconds"]) == pytest.approx([120, 300]) and stages.loc["babble", "reused"].all()
    assert stages.loc["features", "seconds"] == pytest.approx(80) and stages.loc["features", "reused"]
    assert stages.loc["tools", "seconds"] == pytest.approx(90 - 5 - 3)
    assert not stages.loc[["body", "evaluate", "tools"], "reused"].any()
    assert stages.loc["body", "cpu_seconds"] == pytest.approx(2 * 410 - 2 * 10)
    jobs = times[times.stage == "job"]
    assert sorted(jobs.seconds) == [90, 560]
    text = times_section(times, [0])
    work = (300 + 400 + 100 + 82 + 80 + 120) / 60
    assert f"| 0 | {work:.1f} | {(300 + 80 + 120) / 60:.1f} | {(560 + 90) / 60:.1f} |" in text
    assert f"One seed (seed 0): {work:.0f} minutes of stage work against the target of 15: missed" in text
