"""The whole config schema and what is read off it: tba/config.py's dataclasses with what the
planning methods declare in their modules merged in (tba/evaluation/methods/: each one's own
settings, eval.methods' default list), each setting's declaration by dotted path, the settings
a stage's cache key hashes (`keyed`) and the range of a number (`range_of`).

It stands above the methods it reads, so tba/config.py (which the methods import for
`setting`) imports none of them; code below the stages gets what it needs of a key from the
stage that calls it.
"""

from __future__ import annotations

import dataclasses
import functools
import re
import typing
from dataclasses import field
from typing import Optional

from hydra.core.config_store import ConfigStore
from omegaconf import OmegaConf

from tba import config as base
from tba.config import ConfigError, Range, setting
from tba.evaluation import methods


def _default_methods(*more: str) -> list[str]:
    """${tba_default_methods:a,b}: eval.methods' default list with methods a and b after it
    (Fig. 17 runs every default method and re-planning)."""
    first = methods.defaults()
    return [*first, *(m for m in more if m not in first)]


OmegaConf.register_new_resolver("tba_default_methods", _default_methods, replace=True)


@functools.lru_cache(maxsize=None)
def schema() -> type:
    """Config with what the planning methods declare in their modules (tba/evaluation/methods/):
    each one's own settings merged into its config group, and eval.methods' default list. Built
    on first use, not at import: the methods load torch, which a babbling worker never needs."""
    groups = {"eval": base.EvalConfig, "plan": base.PlanConfig}
    own: dict[str, list[type]] = {g: [] for g in groups}
    for m in methods.builtin():
        for group, cls in m.settings.items():
            if group not in groups:
                raise ConfigError(f"method {m.name!r} declares settings for group {group!r}; a method's settings "
                                  f"go in one of {sorted(groups)}")
            if cls in own[group]:  # one module's settings shared by a family (outcome, outcome_px)
                continue
            taken = {f.name for c in (groups[group], *own[group]) for f in dataclasses.fields(c)}
            clash = taken & {f.name for f in dataclasses.fields(cls)}
            if clash:
                raise ConfigError(f"method {m.name!r} declares {group}.{sorted(clash)}, which another setting has")
            own[group].append(cls)
    defaults = methods.defaults()
    plan = dataclasses.make_dataclass("PlanConfig", [], bases=(*reversed(own["plan"]), base.PlanConfig))
    eval_ = dataclasses.make_dataclass("EvalConfig", [("methods", list[str], setting(
        factory=lambda: list(defaults), key="generate"))], bases=(*reversed(own["eval"]), base.EvalConfig))
    whole = dataclasses.make_dataclass("Config", [
        ("plan", plan, setting(factory=plan, key="generate")),
        ("eval", eval_, field(default_factory=eval_))], bases=(base.Config,))
    for cls in (plan, eval_, whole):  # found again by name (`__getattr__`): a composed config pickles its types
        cls.__module__ = __name__
    return whole


BUILT = ("Config", "EvalConfig", "PlanConfig")  # the classes schema() builds, by name


def __getattr__(name: str):
    """tba.schema.Config / EvalConfig / PlanConfig: the built schema's classes, which a pickled
    config (a spawned process's, a launcher's job) names, found again in the process that loads it."""
    if name not in BUILT:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    whole = schema()
    nested = {f.name: f.type for f in dataclasses.fields(whole)}
    return {"Config": whole, "EvalConfig": nested["eval"], "PlanConfig": nested["plan"]}[name]


def register_configs() -> None:
    ConfigStore.instance().store(name="tba_schema", node=schema())


def _value_type(hint):
    """The type a field holds, Optional and lists unwrapped: list[Segment] -> Segment."""
    if typing.get_origin(hint) is typing.Union:
        hint = next(a for a in typing.get_args(hint) if a is not type(None))
    while typing.get_origin(hint) is list:
        hint = typing.get_args(hint)[0]
    return hint


@functools.lru_cache(maxsize=None)
def declarations() -> dict[str, dict]:
    """Every field of the schema by dotted path (list items unnumbered: tool.segments.length):
    its range, the value type, its own cache-key tags (`own_key`) and the key tags and reason
    in force for it (`key`, `why`: its own, else its enclosing field's)."""
    out: dict[str, dict] = {}

    def walk(cls, prefix: str, outer: dict) -> None:
        hints = typing.get_type_hints(cls)
        for f in dataclasses.fields(cls):
            own_key, why = f.metadata.get("key", ()), f.metadata.get("why")
            declared = bool(own_key or why)
            d = {"range": f.metadata.get("range"), "type": _value_type(hints[f.name]), "own_key": own_key,
                 "key": own_key if declared else outer["key"], "why": why if declared else outer["why"]}
            out[prefix + f.name] = d
            if dataclasses.is_dataclass(d["type"]):
                walk(d["type"], f"{prefix}{f.name}.", d)

    walk(schema(), "", {"key": (), "why": None})
    return out


def keyed(stage: str) -> list[str]:
    """The settings whose values `stage`'s cache key hashes, as select() takes them: every field
    declaring a tag that is `stage` or a prefix of it (`extractor` and `extractor.dnn` for
    `extractor.dnn.adam`), a whole subtree where the subtree's field declares it."""
    return [path for path, d in declarations().items()
            if any(stage == tag or stage.startswith(tag + ".") for tag in d["own_key"])]


def range_of(key: str) -> Optional[Range]:
    """The declared range of a dotted config key, list indices allowed (tool.segments.1.width)."""
    d = declarations().get(re.sub(r"\.\d+", "", key))
    return None if d is None else d["range"]
