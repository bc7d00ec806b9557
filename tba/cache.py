"""Stage cache: results stored under a key derived from everything that produced them.

A key hashes the stage's name, its artifact format version, an explicit list of the config
values that determine its result, the keys of the upstream results it consumed, and the
code of the modules that compute it (their syntax tree, so that an edit of a comment or a
docstring, where this project keeps its measurements, re-keys nothing): a cache entry never
serves results of other settings or of other code. Settings that change only how fast a result is made (worker
counts, chunk sizes) stay out of the key, so changing them is still a cache hit.

An entry is the folder `ROOT/STAGE/KEY/`; it is complete when its main file exists, which
is written last and atomically. Two processes that compute the same entry at once both
finish; the second rename wins and both results are the same.
"""

from __future__ import annotations

import ast
import functools
import hashlib
import importlib.util
import json
import sys
from contextlib import contextmanager
from pathlib import Path
from typing import Iterable, Iterator, Optional, Sequence


PACKAGE = Path(__file__).resolve().parent  # the tba source tree a code hash reads


def _file(module: str, package: Path) -> Optional[Path]:
    """The source file of a module: under `package` for tba's own, else wherever it is found."""
    top, _, rest = module.partition(".")
    if top == "tba":
        base = package.joinpath(*rest.split(".")) if rest else package
        for f in (base.with_suffix(".py"), base / "__init__.py"):
            if f.is_file():
                return f
        if module not in sys.modules:  # not a module at all (a name `from tba.x import name` imports)
            return None
        # a module a package's __path__ finds outside the tree (a method module of one's own
        # placed beside the built-in ones): hashed from where it is
    spec = importlib.util.find_spec(module)
    return Path(spec.origin) if spec is not None and spec.origin not in (None, "built-in", "frozen") else None


@functools.lru_cache(maxsize=None)
def _imported_names(source: bytes, here: str) -> frozenset[str]:
    """Every module name `source` (a module of package `here`) imports, relative ones resolved;
    by source, so a copied tree (tests' planted edits) parses only what it changed."""
    named: set[str] = set()
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Import):
            named.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:  # relative: up level - 1 packages from this one
                parts = here.split(".")[:len(here.split(".")) - node.level + 1]
                base = ".".join(parts + [base] if base else parts)
            named.add(base)
            named.update(f"{base}.{a.name}" for a in node.names)  # `from pkg import module`
    return frozenset(named)


@functools.lru_cache(maxsize=None)
def imports(module: str, package: Path = PACKAGE) -> tuple[str, ...]:
    """The modules of `module`'s own package (its first name: tba, or a user's) that its
    source imports anywhere, inside functions too, read off the syntax tree (nothing runs)."""
    f = _file(module, package)
    if f is None:
        raise ModuleNotFoundError(f"no module {module!r} to hash")
    here = module if f.name == "__init__.py" else module.rpartition(".")[0]
    top = module.partition(".")[0]
    named = _imported_names(f.read_bytes(), here)
    found = set()
    for name in named:
        if name.partition(".")[0] != top:
            continue
        while name and _file(name, package) is None:  # `from m import function`: the module m
            name = name.rpartition(".")[0]
        if name:
            found.add(name)
    found.discard(module)
    return tuple(sorted(found))


@functools.lru_cache(maxsize=None)
def closure(roots: tuple[str, ...], package: Path = PACKAGE) -> tuple[str, ...]:
    """Every module `roots` import, transitively (their packages' __init__ included): the
    code a result computed by `roots` can depend on."""
    seen: set[str] = set()
    todo = list(roots)
    while todo:
        m = todo.pop()
        if m in seen:
            continue
        seen.add(m)
        parents = [m.rsplit(".", k)[0] for k in range(1, m.count(".") + 1)]  # importing a.b.c runs a and a.b
        todo += [*imports(m, package), *parents]
    return tuple(sorted(seen))


@functools.lru_cache(maxsize=None)
def _hash_of(module: str, package: Path) -> str:
    """The hash of a module's code: its syntax tree without docstrings (comments are not in it)."""
    return _tree_hash(_file(module, package).read_bytes())


@functools.lru_cache(maxsize=None)
def _tree_hash(source: bytes) -> str:
    tree = ast.parse(source)
    for node in ast.walk(tree):
        body = getattr(node, "body", None)
        if (isinstance(node, (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef)) and body
                and isinstance(body[0], ast.Expr) and isinstance(body[0].value, ast.Constant)
                and isinstance(body[0].value.value, str)):
            node.body = body[1:] or [ast.Pass()]
    return hashlib.sha256(ast.dump(tree).encode()).hexdigest()


def code_hash(roots: Sequence[str], package: Optional[Path] = None) -> str:
    """One hash of the source of every module in the import closure of `roots`."""
    package = PACKAGE if package is None else package
    mods = closure(tuple(sorted(set(roots))), package)
    return hashlib.sha256("".join(m + _hash_of(m, package) for m in mods).encode()).hexdigest()[:16]


def key(stage: str, version: int, payload: dict, upstream: Iterable[tuple[str, str]] = (),
        code: Sequence[str] = ()) -> str:
    """A stage's cache key. `upstream` is an ordered list of (label, key) pairs: order is kept,
    so [L, C] and [C, L] are different keys. `code`: the modules that compute the result (the
    stage's own module); the key hashes their whole import closure."""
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
