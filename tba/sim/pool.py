"""Worker processes for the simulator: how many, and a pool that ends with its parent.

Kept out of every cache key on purpose: how results are made in parallel never changes
what they are (tests/test_babble.py checks the single-process result is the same).
"""

from __future__ import annotations

import contextvars
import functools
import multiprocessing as mp
import os
import threading
import time
from concurrent.futures import ProcessPoolExecutor
from contextlib import contextmanager
from typing import Callable, Iterator, Optional

from tba.config import ConfigError


def worker_count(babble) -> int:
    """babble.workers (0 = one per core), or 1 inside a parallel launcher's worker that
    cannot start processes of its own (see foreign_start_method)."""
    if babble.workers < 0:
        raise ConfigError(f"babble.workers must be >= 0 (0 = one per core), got {babble.workers}")
    workers = babble.workers or len(os.sched_getaffinity(0))
    method = foreign_start_method()
    if workers > 1 and method is not None:
        _say_in_process(method, workers)
        return 1
    return workers


def foreign_start_method() -> Optional[str]:
    """The start method this process was made with when multiprocessing itself does not know
    it: joblib's loky workers (hydra/launcher=joblib) report 'loky', and a child spawned from
    one dies with "cannot find context for 'loky'". The launcher already runs one job per
    core, so such a job simulates in its own process."""
    method = mp.get_start_method(allow_none=True)
    return method if method is not None and method not in mp.get_all_start_methods() else None


@functools.lru_cache(maxsize=None)
def _say_in_process(method: str, workers: int) -> None:
    print(f"babble: this job runs in a '{method}' worker of a parallel launcher, which cannot host a process "
          f"pool: simulating in this process instead of {workers} workers (babble.workers)", flush=True)


def _end_with(parent: int) -> None:
    """Worker initializer: exit once `parent` is gone. A parent killed with -9 never shuts its
    pool down, and its idle workers would otherwise wait on the task queue for ever."""

    def watch() -> None:
        while os.getppid() == parent:
            time.sleep(1.0)
        os._exit(1)

    threading.Thread(target=watch, name="end-with-parent", daemon=True).start()


def make_pool(workers: int) -> ProcessPoolExecutor:
    # spawn, not fork: a forked child must not inherit the parent's GL or MLflow threads
    return ProcessPoolExecutor(max_workers=workers, mp_context=mp.get_context("spawn"),
                               initializer=_end_with, initargs=(os.getpid(),))


@contextmanager
def on_demand(babble) -> Iterator[Callable[..., Optional[ProcessPoolExecutor]]]:
    """Yields pool_for(jobs=None): babble.workers processes, made on the first call and shut at
    the end, so a run whose every result is cached starts none; None (run in this process) for
    one worker, or when that first call has fewer than two chunks of jobs to share out."""
    made: list = []

    def pool_for(jobs: Optional[int] = None) -> Optional[ProcessPoolExecutor]:
        if not made:
            workers = worker_count(babble)
            few = jobs is not None and jobs < 2 * max(1, babble.chunk)
            made.append(make_pool(workers) if workers > 1 and not few else None)
        return made[0]

    try:
        yield pool_for
    finally:
        if made and made[0] is not None:
            made[0].shutdown()


_SHARED: contextvars.ContextVar[Optional[Callable]] = contextvars.ContextVar("tba_shared_pool", default=None)


@contextmanager
def sharing(babble) -> Iterator[None]:
    """Within it, every babbling that simulates in parallel uses one pool (shared_pool), made
    when the first needs it and shut at the end: several tools' data sets, one start-up."""
    with on_demand(babble) as pool_for:
        token = _SHARED.set(pool_for)
        try:
            yield
        finally:
            _SHARED.reset(token)


def shared_pool() -> Optional[ProcessPoolExecutor]:
    """The pool of the enclosing `sharing()` (made now if need be); None outside one, or for one worker."""
    pool_for = _SHARED.get()
    return None if pool_for is None else pool_for()
