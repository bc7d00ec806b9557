"""Stage cache: results stored under a key derived from everything that produced them.

A key hashes the stage's name, its artifact format version, an explicit list of the config
values that determine its result, the keys of the upstream results it consumed, and the
source code of the modules that compute it: a cache entry never serves results of other
settings or of other code. Settings that change only how fast a result is made (worker
counts, chunk sizes) stay out of the key, so changing them is still a cache hit.

An entry is the folder `ROOT/STAGE/KEY/`; it is complete when its main file exists, which
is written last and atomically. Two processes that compute the same entry at once both
finish; the second rename wins and both results are the same.
"""

from __future__ import annotations

import functools
import hashlib
import importlib.util
import json
from contextlib import contextmanager
from pathlib import Path
from typing import Iterable, Iterator, Sequence


def source_text(module: str) -> bytes:
    """The source file of a tba module (what a code hash reads)."""
    spec = importlib.util.find_spec(module)
    if spec is None or spec.origin is None:
        raise ModuleNotFoundError(f"no module {module!r} to hash")
    return Path(spec.origin).read_bytes()


@functools.lru_cache(maxsize=None)
def _hash_of(module: str) -> str:
    return hashlib.sha256(source_text(module)).hexdigest()


def code_hash(modules: Sequence[str]) -> str:
    """One hash of the source of `modules` (in the order given)."""
    return hashlib.sha256("".join(_hash_of(m) for m in modules).encode()).hexdigest()[:16]


def key(stage: str, version: int, payload: dict, upstream: Iterable[tuple[str, str]] = (),
        code: Sequence[str] = ()) -> str:
    """A stage's cache key. `upstream` is an ordered list of (label, key) pairs: order is kept,
    so [L, C] and [C, L] are different keys."""
    blob = json.dumps({"stage": stage, "version": version, "config": payload,
                       "upstream": [list(u) for u in upstream], "code": code_hash(code)},
                      sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(blob.encode()).hexdigest()[:20]


def entry(root: str | Path, stage: str, cache_key: str) -> Path:
    return Path(root).expanduser().resolve() / stage / cache_key


@contextmanager
def lock(entry: Path) -> Iterator[None]:
    """Hold the entry's lock: one process computes an entry, any other waits, then finds it
    complete. A killed holder's lock is released by the operating system."""
    from filelock import FileLock, Timeout

    entry.mkdir(parents=True, exist_ok=True)
    held = FileLock(str(entry / ".lock"))
    try:
        held.acquire(timeout=0)
    except Timeout:
        print(f"  waiting for another process to finish {entry}", flush=True)
        held.acquire()
    try:
        yield
    finally:
        held.release()
