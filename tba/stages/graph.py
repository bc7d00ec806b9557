"""The pipeline as a declared graph: which stages' results each stage consumes, and each cache
key and derived config computed once per invocation.

A stage's key hashes its own config fields, its code (its module's import closure,
tba/cache.py) and the keys of the upstream results it declares (tba/pipeline.py `key`;
tba.stages.STAGES says which stages it may declare). An invocation is one outermost
`pipeline.run` (`@graph.invocation`): within it configs are not changed (stages derive new
ones, through `memo` too), so a config object identifies its content, and the memo holds
every config it saw, so no object id is reused while it lives.
"""

from __future__ import annotations

import contextvars
import functools
from collections import Counter
from typing import Callable, Optional

_MEMO: contextvars.ContextVar[Optional[dict]] = contextvars.ContextVar("tba_graph_memo", default=None)
_DEPTH: contextvars.ContextVar[int] = contextvars.ContextVar("tba_invocation_depth", default=0)
computed: Counter = Counter()  # what was computed (not answered from the memo), by name: the tests count it


def memo(name: str, cfg, compute: Callable[[], object], *args) -> object:
    """compute() for (name, this config object, args), once per invocation (every time outside one)."""
    table = _MEMO.get()
    if table is None:
        computed[name] += 1
        return compute()
    k = (name, id(cfg), args)
    if k not in table:
        computed[name] += 1
        table[k] = (cfg, compute())  # the config is kept so its id stays its own
    return table[k][1]


def shared(fn: Callable) -> Callable:
    """Decorate a function of configs: the outermost call opens the memo, nested calls share it
    (a key asked for outside a run derives each upstream config and key once, not once a path)."""

    @functools.wraps(fn)
    def wrapped(*args, **kwargs):
        if _MEMO.get() is not None:
            return fn(*args, **kwargs)
        token = _MEMO.set({})
        try:
            return fn(*args, **kwargs)
        finally:
            _MEMO.reset(token)

    return wrapped


def invocation(run: Callable) -> Callable:
    """Decorate a stage's run: the outermost call opens the memo, nested calls share it."""
    run = shared(run)

    @functools.wraps(run)
    def wrapped(*args, **kwargs):
        depth = _DEPTH.set(_DEPTH.get() + 1)
        try:
            return run(*args, **kwargs)
        finally:
            _DEPTH.reset(depth)

    return wrapped


def outermost() -> bool:
    """Within a decorated run: whether this call is the invocation's first, not one nested in it."""
    return _DEPTH.get() == 1
