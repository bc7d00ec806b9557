"""The numbers the top-level README quotes, written from the committed report's numbers.csv
and claims.csv between two markers, so that they cannot drift from it:

    python -m tba.report.quote        # rewrites the block in README.md from reports/paper/

tests/test_readme.py fails when the block differs from what this writes from the report.
"""

from __future__ import annotations

import argparse
import re
from pathlib import Path

import pandas as pd

from tba import artifacts
from tba.report import findings

ROOT = Path(__file__).resolve().parents[2]
BEGIN = "<!-- quoted from reports/paper/ by `python -m tba.report.quote`: edit there, not here -->"
END = "<!-- end of the quoted numbers -->"


def block(report: Path) -> str:
    """The README's quoted numbers: which claims hold, and the task beside its baselines."""
    nums = pd.read_csv(report / "numbers.csv")
    claims = pd.read_csv(report / "claims.csv", keep_default_na=False)  # "n/a" is a verdict, not a missing value
    held = claims[claims.holds == "yes"]
    seeds = sorted(nums.seed.unique())
    page = report / "README.md"
    commits = re.search(r"runs of commit ([0-9a-f, ]+)", page.read_text()) if page.exists() else None
    lost = findings.lost_link(nums)
    why = "every link of the chain from goal image to outcome beats its trivial answer."
    if lost is not None:
        here = findings.mean(nums, "fig17", f"chain.{lost}_px.all")
        base = findings.mean(nums, "fig17", f"chain.{lost}_baseline_px.all")
        what, trivial = findings.LINKS[lost]
        why = (f"the goal is lost at the **{lost}** link of the chain from goal image to outcome: {what} is no "
               f"better than \"{trivial}\" ({here:.1f} against {base:.1f} px, medians over goals).")
    return "\n".join([
        BEGIN,
        f"Over seeds {', '.join(map(str, seeds))} at paper scale (runs of commit "
        f"{commits.group(1).strip()[:7] if commits else 'unknown'}), **{len(held)} of the paper's {len(claims)} "
        "claims hold**:", "", *[f"- {c}" for c in held.claim], "",
        *[line for (fig, feat), what in findings.task_runs(nums).items()
          for line in (f"Goal-image planning ({what}; mean over seeds):", "", findings.task_table(nums, fig, feat).rstrip(), "")],
        f"Why the paper's pipeline falls short: {why}",
        END])


def update(readme: Path, report: Path) -> bool:
    """Rewrite the block in `readme` (atomically); True when it changed. The markers must be there."""
    text = readme.read_text()
    if BEGIN not in text or END not in text:
        raise ValueError(f"{readme} has no quoted-numbers block: put the lines\n{BEGIN}\n{END}\nwhere it goes")
    head, rest = text.split(BEGIN, 1)
    new = head + block(report) + rest.split(END, 1)[1]
    if new != text:
        artifacts.write_text(readme, new)
    return new != text


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--readme", type=Path, default=ROOT / "README.md")
    ap.add_argument("--report", type=Path, default=ROOT / "reports" / "paper")
    a = ap.parse_args()
    print(f"{a.readme}: {'rewritten' if update(a.readme, a.report) else 'already up to date'}")


if __name__ == "__main__":
    main()
