"""The README is a front door whose numbers are the committed report's (tba/report/quote.py)."""

from __future__ import annotations

import re
from pathlib import Path

import pandas as pd

from tba.report import quote

ROOT = Path(__file__).resolve().parents[1]
README, REPORT = ROOT / "README.md", ROOT / "reports" / "paper"


def test_the_readme_quotes_the_committed_reports_numbers_as_they_are_now():
    text = README.read_text()
    quoted = text[text.index(quote.BEGIN):text.index(quote.END) + len(quote.END)]
    assert quoted == quote.block(REPORT), "README drifted from reports/paper/: run python -m tba.report.quote"
    # and the block's rates are numbers.csv's means over seeds (the planner's at 4 px, say)
    # (the paper's pipeline's table, then the best recipe's)
    nums = pd.read_csv(REPORT / "numbers.csv")
    rows = [line for line in quoted.splitlines() if line.startswith("| the planner (plan)")]
    for row, (fig, feat) in zip(rows, [("fig17", "dnn"), ("fig17_best", "spatial")], strict=True):
        plan = nums[(nums.figure == fig) & (nums.quantity == "plan.success.all.r4") & (nums.features == feat)]
        assert re.split(r"\s*\|\s*", row)[3] == f"{100 * plan.value.mean():.0f} %"


def test_a_changed_report_rewrites_the_quote_and_a_readme_without_markers_is_told_how(tmp_path):
    report = tmp_path / "paper"
    report.mkdir()
    nums = pd.read_csv(REPORT / "numbers.csv")
    nums.loc[nums.quantity == "plan.success.all.r4", "value"] = 0.77
    nums.to_csv(report / "numbers.csv", index=False)
    (report / "claims.csv").write_text((REPORT / "claims.csv").read_text())
    readme = tmp_path / "README.md"
    readme.write_text(f"intro\n{quote.BEGIN}\nold\n{quote.END}\nrest\n")
    assert quote.update(readme, report) and "| 77 % |" in readme.read_text()
    assert readme.read_text().startswith("intro\n") and readme.read_text().endswith("rest\n")
    assert not quote.update(readme, report)  # already up to date
    readme.write_text("no markers\n")
    try:
        quote.update(readme, report)
    except ValueError as err:
        assert quote.BEGIN in str(err)
    else:
        raise AssertionError("a README without the markers was accepted")


def test_the_readme_stays_a_front_door():
    assert len(README.read_text().splitlines()) <= 250
