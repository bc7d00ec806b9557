"""The sweeps' studies beside the paper's figures: questions the paper leaves open, each one
sweep (sweeps/EXPERIMENT.yaml) read from the MLflow store into a table, a figure and a README
section (tba/report/study.py). The paper's report carries every study its store holds, and
each has a command of its own (`python -m tba.report.NAME`).
"""

from __future__ import annotations

import importlib
from types import ModuleType

import pandas as pd

from tba import experiments

STUDIES: tuple[ModuleType, ...] = tuple(importlib.import_module(f"tba.report.{name}") for name in experiments.STUDIES)


def held(runs: pd.DataFrame, scale: str) -> list[tuple[ModuleType, pd.DataFrame]]:
    """(study, its table) for every study with finished runs at `scale` in the store."""
    return [(s, t) for s in STUDIES if not (t := s.table(runs, scale)).empty]
