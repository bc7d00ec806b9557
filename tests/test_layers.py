"""The package's layers, read off every module's imports (inside functions too, as the cache's
code hash reads them: tba/cache.py `imports`): no import runs back up a layer and no modules
import each other in a loop, so each layer can be read, and tested, on what lies below it."""

from __future__ import annotations

from pathlib import Path
from typing import Optional

from tba import cache
from tests.conftest import planted_edit

# low to high: a module imports only from its own layer and those below it. The ground (config,
# cache, artifacts, tracking, figures, ...) is every module in none of these.
LAYERS = ("tba.sim", "tba.features", "tba.model", "tba.evaluation", "tba.schema", "tba.report", "tba.stages",
          "tba.validate", "tba.pipeline", "tba.cli", "tba.bench")


def modules(package: Path) -> list[str]:
    return sorted(".".join(("tba", *f.relative_to(package).with_suffix("").parts)).removesuffix(".__init__")
                  for f in package.rglob("*.py"))


def layer(module: str) -> int:
    """Its place in LAYERS, -1 for the ground."""
    return next((i for i, p in enumerate(LAYERS) if module == p or module.startswith(p + ".")), -1)


def upward(package: Path) -> list[str]:
    """'module -> import' for every import that runs back up a layer."""
    return [f"{m} -> {i}" for m in modules(package) for i in cache.imports(m, package) if layer(i) > layer(m)]


def loop(package: Path) -> Optional[list[str]]:
    """A loop of modules importing each other, if there is one."""
    graph = {m: sorted(cache.imports(m, package)) for m in modules(package)}
    done: set[str] = set()

    def walk(path: list[str]) -> Optional[list[str]]:
        for n in graph.get(path[-1], []):
            if n in path:
                return path[path.index(n):] + [n]
            if n not in done and (found := walk([*path, n])):
                return found
        done.add(path[-1])
        return None

    return next((found for m in graph if m not in done and (found := walk([m]))), None)


def test_no_module_imports_from_a_layer_above_its_own():
    assert not upward(cache.PACKAGE), "imports that run back up a layer:\n" + "\n".join(upward(cache.PACKAGE))


def test_no_modules_import_each_other_in_a_loop():
    assert loop(cache.PACKAGE) is None, " -> ".join(loop(cache.PACKAGE))


def test_an_import_that_runs_back_up_or_closes_a_loop_is_found(tmp_path, monkeypatch):
    # the simulator asking for the pipeline's stages: both up a layer and a loop (stages import sim)
    tree = planted_edit(tmp_path, monkeypatch, "tba.sim.babble", "\n\ndef _planted():\n    from tba.stages import babble\n")
    assert "tba.sim.babble -> tba.stages.babble" in upward(tree)
    assert {"tba.sim.babble", "tba.stages.babble"} <= set(loop(tree))
