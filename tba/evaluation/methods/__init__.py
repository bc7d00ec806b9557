"""The methods a goal is attempted with, behind one interface (docs/method.md, "The compared methods").

A method proposes joints for a batch of one tool's goals: `propose(ctx, goals, name)` returns
{samples (B, T, J) rad (a NaN row: goal not attempted), loss (B,), steps (B,) model
rollout-steps, seconds (B,)} and any arrays of its own (stored as `<name>.<key>`). It declares
what it uses: the learned model (else its results depend on the goal set alone, and evaluate
shares its executions across extractors, bodies and planner settings), the simulator itself,
the goal episode's own recorded motion.

`eval.methods` names them: the built-in ones are the modules of this package (each defines
METHOD); any other is `package.module:ATTRIBUTE`, a Method of your own. A new method is one
file here, and its METHOD declares all the rest reads: its own settings (dataclasses the schema
adds to their config group, tba/schema.py), whether a plain run attempts it
(`defaults`: eval.methods' default list, and Fig. 17's), its role in the report (a planner or a
baseline: Fig. 17's lines and the summary's task table; else the tables alone) and any figures
of its own the evaluate stage draws.
"""

from __future__ import annotations

import dataclasses
import importlib
import pkgutil
import re
from dataclasses import dataclass
from enum import Enum
from typing import Callable, Optional

import numpy as np
import torch

from tba.config import ConfigError


class Role(str, Enum):
    """How the report shows a method's results."""

    planner = "planner"  # a line of Fig. 17 (solid) and a row of the summary's task table
    baseline = "baseline"  # a dashed line of Fig. 17 and a row of the task table
    table = "table"  # the tables only


@dataclass(frozen=True)
class Method:
    name: str
    propose: Callable[["Context", "Goals", str], dict]
    role: Role = Role.table
    label: str = ""  # what the report calls it ("the nearest training motion"); "": its name
    # the names it is attempted under by a run that does not set eval.methods (and by Fig. 17's):
    # (), none; (name,); or several of a family (shoot, shoot10x)
    defaults: tuple[str, ...] = ()
    # its own settings: {config group: a dataclass of setting(...) fields}, merged into that
    # group by the schema (tba/schema.py), so `eval.<field>=...` sets them
    settings: dict = dataclasses.field(default_factory=dict)
    # figures of its own, drawn by the evaluate stage after every method ran:
    # figures(cfg, gen, table, pool_for, output) (tba/evaluation/evaluate.py)
    figures: Optional[Callable] = None
    uses_model: bool = True  # the learned body model (and so the extractor, the body and the planner settings)
    uses_simulator: bool = False  # tries motions in the simulator itself before it proposes one
    uses_goal_motion: bool = False  # reads the goal episode's own recorded motion
    # reads the object's pixel through the pixel readout, which learnt it from the training
    # frames' recorded object positions (labels no other learned part sees)
    uses_labels: bool = False
    pattern: Optional[str] = None  # names it answers to (a regular expression); None: `name` alone

    def flags(self) -> str:
        used = [k for k, v in (("model", self.uses_model), ("simulator", self.uses_simulator),
                               ("goal_motion", self.uses_goal_motion), ("labels", self.uses_labels)) if v]
        return ",".join(used) or "nothing"


@dataclass
class Goals:
    """One tool's goals, as every method sees them."""

    tool: str
    tool_index: int  # its place in eval.tools (part of the candidates' seeds)
    gc: object  # the babbling config of its goal episodes (scene, tool, object starts)
    x0: np.ndarray  # (B, io) the start frame: features and normalised joints
    goal_f: np.ndarray  # (B, F) the goal image's features
    start_joints: np.ndarray  # (B, J) start pose (rad)
    object_xy: np.ndarray  # (B, 2) object start (m)
    goal_px: np.ndarray  # (B, 2) the goal's final object position in the image
    episode: np.ndarray  # (B,) the goal episode's index in its babbling set
    seeds: np.ndarray  # (B, 4) generator seed of each goal's candidates
    goal_joints: np.ndarray  # (B, T, J) the goal episode's own motion (only methods that declare it read it)
    world: dict  # what the world these goals run in is (the babble stage's key payload of gc): part of cache keys


@dataclass
class Context:
    """What a method may use besides the goals."""

    cfg: object
    model: object  # the trained MTRNN, every weight fixed
    known: object  # tba.evaluation.known.Known
    plan_steps: int  # the planner's rollout-steps per goal: random shooting's budget unit
    pool: Callable[[int], object]  # pool(jobs): the simulator's worker pool (tba.sim.execute.pool_on_demand)
    extractor: object = None  # the feature extractor (tba.features.extractor), for methods that look again
    # readout(): (the pixel readout of the extractor's features, the object's usual place),
    # fitted on first use (tba/features/readout.py)
    readout: Optional[Callable[[], tuple]] = None


def device() -> torch.device:
    return torch.device("cuda" if torch.cuda.is_available() else "cpu")


def builtin() -> list[Method]:
    """The METHOD of every module of this package."""
    mods = (importlib.import_module(f"{__name__}.{m.name}") for m in pkgutil.iter_modules(__path__))
    return [m.METHOD for m in mods if hasattr(m, "METHOD")]


def defaults() -> list[str]:
    """eval.methods' default: the names the built-in methods declare in `defaults`; the planner
    first, then the other planners, the baselines and the rest (the report's order too)."""
    order = list(Role)
    named = [(n, m.role) for m in builtin() for n in m.defaults]
    return [n for n, _ in sorted(named, key=lambda nr: (nr[0] != "plan", order.index(nr[1])))]


def described(name: str) -> Optional[Method]:
    """The built-in method a run's name stands for (its role and label), None for one of a
    user's own modules, which the report shows in its tables only."""
    try:
        return resolve(name) if ":" not in name else None
    except ConfigError:
        return None


def resolve(name: str) -> Method:
    """The method `name` stands for: a built-in one, named `name`, or package.module:ATTRIBUTE,
    named by its own Method.name."""
    if ":" in name:
        mod, _, attr = name.partition(":")
        try:
            m = getattr(importlib.import_module(mod), attr)
        except (ImportError, AttributeError) as err:
            raise ConfigError(f"eval.methods: cannot load {name!r} ({err}): give package.module:ATTRIBUTE of a "
                              f"tba.evaluation.methods.Method") from err
        if not isinstance(m, Method):
            raise ConfigError(f"eval.methods: {name!r} is a {type(m).__name__}, not a tba.evaluation.methods.Method")
        if not re.fullmatch(r"[A-Za-z][A-Za-z0-9_]*", m.name):
            raise ConfigError(f"eval.methods: {name!r} is named {m.name!r}: a method's name is letters, digits and _ "
                              f"(it names metrics and table rows)")
        return m  # its own name: metrics and tables say eval.<name>
    for m in builtin():
        if re.fullmatch(m.pattern or re.escape(m.name), name):
            return dataclasses.replace(m, name=name)
    known = ", ".join(sorted(m.name + (f" (names {m.pattern})" if m.pattern else "") for m in builtin()))
    raise ConfigError(f"eval.methods: unknown method {name!r}; known: {known}, or package.module:ATTRIBUTE")


def selected(cfg) -> list[Method]:
    """cfg.eval.methods resolved, `plan` first (the method every comparison is against)."""
    names = list(cfg.eval.methods)
    if "plan" not in names:
        raise ConfigError(f"eval.methods={names} lacks 'plan': every comparison is the planner against the others")
    got = [resolve(n) for n in ["plan", *(n for n in names if n != "plan")]]
    if len({m.name for m in got}) != len(got):
        raise ConfigError(f"eval.methods={names} names a method twice (by {[m.name for m in got]})")
    return got


def source_module(m: Method) -> str:
    """The module whose source, with all it imports, computes m (part of generate's cache key)."""
    return m.propose.__module__


def timed(fn: Callable[[], dict], n: int) -> dict:
    """fn()'s proposal with seconds (n,) per goal measured around it, when it did not set its own."""
    import time

    t0 = time.perf_counter()
    out = fn()
    out.setdefault("seconds", np.full(n, (time.perf_counter() - t0) / max(n, 1)))
    return out
