"""The tiny pipeline's evaluate results, stored under tests/data/golden_tiny/ so that a change
meant to leave results alone (a restructuring, a speed-up) is checked to: test_evaluate.py
compares a fresh run with them.

    OMP_NUM_THREADS=1 python -m tests.golden    # rewrite them from the current code (then say why in the commit)

Timings and cost figures vary from run to run and are left out; everything else the seed fixes,
on any x86-64 CPU: tests/conftest.py holds the float kernels to AVX2 (stored on an AMD EPYC
without AVX-512; an earlier store, made on a CPU with it, did not hold here).
"""

from __future__ import annotations

import json
import os
import sys
import tempfile
from pathlib import Path

from tests import conftest  # first: it holds the float kernels to AVX2 before numpy and torch load

import pandas as pd  # noqa: E402

from tba import pipeline  # noqa: E402

STORED = Path(os.environ.get("TBA_GOLDEN_DIR", Path(__file__).parent / "data" / "golden_tiny"))
# metrics that measure the machine, not the result
UNSTABLE = ("seconds", "minutes", "cost", "time")


def results(st) -> tuple[pd.DataFrame, dict[str, float]]:
    """The per-goal table and the seed-fixed metrics of an evaluate stage's cache entry."""
    table = pd.read_csv(st.outputs / "tables" / "goals.csv")
    table = table.drop(columns=[c for c in table.columns if any(u in c for u in UNSTABLE)])
    metrics = json.loads((st.dir / "metrics.json").read_text())
    return table, {k: v for k, v in sorted(metrics.items()) if not any(u in k for u in UNSTABLE)}


def stored() -> tuple[pd.DataFrame, dict[str, float]]:
    return pd.read_csv(STORED / "goals.csv"), json.loads((STORED / "metrics.json").read_text())


def main() -> None:
    from tests.test_evaluate import evaluated_config

    with tempfile.TemporaryDirectory() as tmp:
        cfg = conftest.tiny_pipeline_config(Path(tmp) / "cache", f"sqlite:///{tmp}/mlflow.db")
        pipeline.run("tools", cfg, quiet=True)  # as the tests' session fixture runs it first
        table, metrics = results(pipeline.run("evaluate", evaluated_config(cfg), quiet=True))
    STORED.mkdir(parents=True, exist_ok=True)
    table.to_csv(STORED / "goals.csv", index=False)
    (STORED / "metrics.json").write_text(json.dumps(metrics, indent=1) + "\n")
    print(f"{len(table)} goals, {len(metrics)} metrics -> {STORED}", file=sys.stderr)


if __name__ == "__main__":
    main()
