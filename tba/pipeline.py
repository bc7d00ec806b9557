"""The runner: every stage run, loaded and keyed from its declaration.

A stage module (tba/stages/<name>.py) declares itself as `SPEC`, a tba.stages.stage.Stage
(its name, version, main file, inputs, compute, load, summary, and where the defaults do not
fit, the settings and code its key hashes, its key, its entry's key, what it logs, its tool and
run name; the inputs rule is there), and imports no other stage; tba.stages.STAGES lists the
stages and what each may consume. An uncached stage (report) is a tba.stages.stage.Uncached.

run(stage, cfg) validates the config once, derives every key once (graph.memo), opens the
stage's cache entry and MLflow run (tba/stages/entry.py: lock, FAILED on error) and hands
compute and load the inputs (`Inputs`: each upstream result produced when first read).
"""

from __future__ import annotations

import importlib
from collections.abc import Mapping
from contextlib import nullcontext
from typing import Optional

from tba import cache, progress, tracking
from tba.config import select
from tba import stages
from tba.schema import keyed
from tba.stages import graph
from tba.stages.entry import Entry, opened, summary
from tba.stages.stage import Stage, Uncached
from tba.validate import validate


def requested(cfg) -> str:
    """The stage `stage=` names: generate with a goal image of the user's is the goal_image stage."""
    return "goal_image" if cfg.stage == "generate" and cfg.goal_image else cfg.stage


def spec(stage: str) -> Stage | Uncached:
    """What the stage declares (its module's SPEC)."""
    if stage not in stages.STAGES:
        raise ValueError(f"unknown stage {stage!r}: the stages are {', '.join(stages.STAGES)}")
    return importlib.import_module(f"tba.stages.{stage}").SPEC


def declared(stage: str, cfg) -> dict:
    """The stage's inputs, each checked to be of a stage tba.stages.STAGES says it consumes."""
    ins = graph.memo(f"{stage}.inputs", cfg, lambda: spec(stage).inputs(cfg))
    wrong = sorted({s for s, _ in ins.values()} - set(stages.STAGES[stage]))
    if wrong:
        raise RuntimeError(f"stage {stage} reads {wrong}, which tba.stages.STAGES does not list for it")
    return ins


def _upstream_keys(stage: str, cfg) -> dict[str, str]:
    return {label: key(s, c) for label, (s, c) in declared(stage, cfg).items()}


@graph.shared
def key(stage: str, cfg) -> str:
    """The cache key of the stage's result: the one results built on it depend on."""
    m = spec(stage)

    def compute() -> str:
        ups = _upstream_keys(stage, cfg)
        if m.key is not None:
            return m.key(cfg, ups)
        payload = m.payload(cfg) if m.payload is not None else select(cfg, keyed(stage))
        code = [f"tba.stages.{stage}", *m.code(cfg)]
        return cache.key(stage, m.version, payload, list(ups.items()), code)

    return graph.memo(stage, cfg, compute)


@graph.shared
def entry_key(stage: str, cfg) -> str:
    """The key of the stage's cache entry (its result's key but where the stage says otherwise)."""
    m = spec(stage)
    if m.entry_key is None:
        return key(stage, cfg)
    return graph.memo(f"{stage}.entry", cfg, lambda: m.entry_key(cfg, _upstream_keys(stage, cfg), key(stage, cfg)))


class _Missing(Exception):
    """An upstream result that a load without a run needs is not in the cache."""


class Inputs(Mapping):
    """A stage's upstream results by label, each produced when first read (see the module's
    docstring); `result(stage, cfg)` produces a result the stage finds it needs while
    computing (a goal set's babbling, a tool first named at evaluation)."""

    def __init__(self, cfg, declared_inputs: dict, st: Optional[Entry]):
        self._declared, self._st, self._got = declared_inputs, st, {}
        self.extra: list[tuple[str, tuple]] = []  # (label, (stage, cfg)) of results found needed while computing

    def __getitem__(self, label: str):
        if label not in self._got:
            self._got[label] = self._result(*self._declared[label])
        return self._got[label]

    def __iter__(self):
        return iter(self._declared)

    def __len__(self) -> int:
        return len(self._declared)

    def result(self, stage: str, cfg):
        self.extra.append((stage, (stage, cfg)))
        return self._result(stage, cfg)

    def _result(self, stage: str, cfg):
        if self._st is None or self._st.hit:
            r = load(stage, cfg)
            if r is not None:
                return r
            if self._st is None:
                raise _Missing(stage)
        return run(stage, cfg, quiet=True, parent=self._st.run.run_id)


@graph.invocation
def run(stage: str, cfg, quiet: bool = False, parent: Optional[str] = None):
    """The stage's result: computed into its cache entry or found there, logged as one MLflow
    run (nested under `parent`), its summary printed unless quiet."""
    if graph.outermost():  # nested calls run on configs derived from this one
        validate(cfg)
    m = spec(stage)
    if isinstance(m, Uncached):
        return m.run(cfg, quiet)
    with opened(cfg, stage, entry_key(stage, cfg), m.main, tool=m.tool(cfg), run_name=m.run_name(cfg),
                parent=parent) as st:
        st.result_key = key(stage, cfg)
        ins = Inputs(cfg, declared(stage, cfg), st)
        if not st.hit:
            set_threads(cfg, torch=stage != "babble")  # babbling runs no torch (and need not import it)
            with training_shown(stage):
                m.compute(cfg, st, ins)
        result = m.load(cfg, st, ins)  # first: a hit's entry is checked before anything is logged from it
        st.publish(headline_patterns(m, cfg), tool_names(cfg))
        used = [consumed(label, s, c) for label, (s, c) in [*declared(stage, cfg).items(), *ins.extra]]
        tracking.log_inputs(st.run, list({(name, k): (label, name, k, e) for label, name, k, e in used}.values()))
        m.log(cfg, st, result)
    if not quiet:
        print(summary(st, *m.summary(cfg, result, st)))
    return result


def training_shown(stage: str):
    """Every fit the stage runs shows its progress lines (tba/model/fit.py `showing`); babbling
    trains nothing, and need not import torch."""
    if stage == "babble":
        return nullcontext()
    from tba.model import fit

    return fit.showing(progress.epochs)


def consumed(label: str, stage: str, cfg) -> tuple[str, str, str, object]:
    """(label, dataset name, cache key, cache entry) of an upstream result a run consumed."""
    tool = spec(stage).tool(cfg)
    return label, f"{stage}-{tool}" if tool else stage, key(stage, cfg), cache.entry(cfg.paths.cache, stage,
                                                                                   entry_key(stage, cfg))


def headline_patterns(m: Stage, cfg) -> tuple[str, ...]:
    """The stage's headline metric patterns, `{R}` spelt as each of eval.headline_radii."""
    from tba.evaluation.stats import radius_name

    radii = [radius_name(r) for r in cfg.eval.headline_radii]
    return tuple(q for p in m.headline for q in ([p.replace("{R}", r) for r in radii] if "{R}" in p else [p]))


def tool_names(cfg) -> set[str]:
    """Every tool a metric name may break a result down by: the shipped and the user's tool
    files, and the tools this config names."""
    from tba.sim.tools import known_tools

    return {*known_tools(), cfg.tool.name, *cfg.eval.tools, *cfg.mtrnn.pb_tools, *cfg.mtrnn.recognize_tools}


def set_threads(cfg, torch: bool = True) -> None:
    """The threads of torch and of the BLAS libraries (numpy's and scipy's OpenBLAS) to
    cfg.threads: both split their sums by the thread count (tba/config.py, `threads`)."""
    import os

    from threadpoolctl import threadpool_limits

    for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):  # libraries loaded later
        os.environ[var] = str(cfg.threads)
    threadpool_limits(cfg.threads)  # the ones loaded already
    if torch:
        import torch as torch_

        torch_.set_num_threads(cfg.threads)


def load(stage: str, cfg):
    """The stage's cached result with the upstream results it holds, without a run; None where
    it or one of them is not in the cache."""
    m = spec(stage)
    entry = cache.entry(cfg.paths.cache, stage, entry_key(stage, cfg))
    if not (entry / m.main).exists():
        return None
    st = Entry(stage, entry_key(stage, cfg), entry, entry / m.main, True, None, result_key=key(stage, cfg))
    try:
        return m.load(cfg, st, Inputs(cfg, declared(stage, cfg), None))
    except _Missing:
        return None
