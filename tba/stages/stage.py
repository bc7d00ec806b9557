"""What a stage declares: tba/pipeline.py runs every stage through this and nothing else.

A stage module ends with `SPEC = Stage(...)`. The runner (tba/pipeline.py) keys its result,
opens its cache entry and MLflow run (tba/stages/entry.py), and on a miss calls
`compute(cfg, st, ins)`, then, hit or miss, `load(cfg, st, ins)`, `log` and `summary`.

**The inputs rule.** `inputs(cfg)` names the upstream results the stage consumes, `{label:
(stage, config)}`, each of a stage tba.stages.STAGES lists for it; their keys are part of this stage's key.
`ins[label]` is that result, produced when first read and then kept: on a miss by running it
(a nested MLflow run; a cache hit there costs a load), on a hit by loading it from the cache
without a run. So a stage reads an input where it needs it, and reading it inside a worker
pool's context (features' babbling) lets the upstream stage share that pool.
`ins.result(stage, config)` produces a result the stage finds it needs only while computing
(a goal set's babbling); it is logged as an input of the run beside the declared ones.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Optional


def _nothing(*args) -> None:
    return None


@dataclass(frozen=True)
class Stage:
    name: str
    version: int  # the entry's format: a new version is a new key
    main: str  # the entry's file written last: the entry is complete once it exists
    inputs: Callable  # (cfg) -> {label: (stage, cfg)}
    compute: Callable  # (cfg, st, ins) -> None: writes the entry (st.output, st.save_metrics, st.main last)
    load: Callable  # (cfg, st, ins) -> the result, read from the entry
    summary: Callable  # (cfg, result, st) -> (headline, {label: path}), printed when it ends
    headline: tuple[str, ...] = ()  # fnmatch patterns of the metrics its MLflow run shows (tracking.headline)
    # the settings its key hashes (cfg) -> dict; None: those declared key=NAME in tba/config.py
    payload: Optional[Callable] = None
    code: Callable = lambda cfg: ()  # modules besides its own whose code its key hashes
    # (cfg, upstream keys) -> the key results built on it depend on; None: the runner's
    key: Optional[Callable] = None
    # (cfg, upstream keys, key) -> the key of its cache entry where it differs from `key`
    entry_key: Optional[Callable] = None
    log: Callable = _nothing  # (cfg, st, result): tags, curves, models beside the entry's metrics and files
    tool: Callable = _nothing  # (cfg) -> the tool its run is of, or None
    run_name: Callable = _nothing  # (cfg) -> its MLflow run's name, or None for the default


@dataclass(frozen=True)
class Uncached:
    """A stage with no cache entry (report): the runner validates the config and calls run."""
    name: str
    run: Callable  # (cfg, quiet) -> its result
