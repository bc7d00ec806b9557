"""Multirun bookkeeping: how many jobs a sweep has, and a line per job as it starts and ends.

Hydra's launchers print little (nothing at all from joblib's workers), so a long sweep such
as `make reproduce` says here which job runs, its number out of how many, and how long
each took.
"""

from __future__ import annotations

import math
import time

from hydra.experimental.callback import Callback
from omegaconf import DictConfig

from tba.progress import clock  # noqa: F401  (tba.reproduce and the report take it from here)


def job_count(config: DictConfig) -> int:
    """Jobs of the multirun `config` describes: the product of its sweeps' lengths, the
    command line's overrides replacing the sweep file's for the same key (BasicSweeper)."""
    from hydra.core.override_parser.overrides_parser import OverridesParser

    params = dict(config.hydra.sweeper.get("params") or {})
    lines = [f"{k}={v}" for k, v in params.items()] + list(config.hydra.overrides.task)
    lengths = {}
    for ov in OverridesParser.create().parse_overrides(lines):
        lengths[ov.get_key_element()] = len(list(ov.sweep_string_iterator())) if ov.is_sweep_override() else 1
    return math.prod(lengths.values())



class Progress(Callback):
    """Hydra callback: `[sweep] job 3/12 started: overrides` and `... finished in 6m30s`."""

    def __init__(self) -> None:
        self.total = 0
        self.t0 = 0.0
        self.started: dict[int, float] = {}

    def on_multirun_start(self, config: DictConfig, **kwargs) -> None:
        self.total, self.t0 = job_count(config), time.monotonic()
        print(f"[sweep] {self.total} jobs", flush=True)

    def on_job_start(self, config: DictConfig, **kwargs) -> None:
        if config.hydra.mode is None or str(config.hydra.mode) != "RunMode.MULTIRUN":
            return
        num = int(config.hydra.job.num)
        self.started[num] = time.monotonic()
        print(f"[sweep] job {num + 1}/{self.total or '?'} started: {config.hydra.job.override_dirname}", flush=True)

    def on_job_end(self, config: DictConfig, job_return, **kwargs) -> None:
        if config.hydra.mode is None or str(config.hydra.mode) != "RunMode.MULTIRUN":
            return
        num = int(config.hydra.job.num)
        took = time.monotonic() - self.started.get(num, time.monotonic())
        print(f"[sweep] job {num + 1}/{self.total or '?'} {job_return.status.name.lower()} in {clock(took)}: "
              f"{config.hydra.job.override_dirname}", flush=True)

    def on_multirun_end(self, config: DictConfig, **kwargs) -> None:
        print(f"[sweep] all {self.total} jobs done in {clock(time.monotonic() - self.t0)}", flush=True)
