"""Cache keys derive their code from the import closure of the module that computes each
stage: an edit to code a result depends on moves that stage's key and every key built on it;
an edit outside every closure moves none. Hashes only: no stage runs."""

from __future__ import annotations

import dataclasses
import functools
import re
from enum import Enum
from pathlib import Path

import numpy as np
import pytest
from omegaconf import OmegaConf

from tba import cache, pipeline, stages
from tba.config import select
from tba.schema import declarations, keyed
from tba.sim import execute
from tba.stages import body, graph
from tests.conftest import compose_config, planted_edit

ORDER = ["babble", "extractor", "features", "body", "tools", "generate", "evaluate"]


@graph.invocation  # one memo: each stage's config and key derived once, as in a run
def all_keys(cfg) -> dict[str, str]:
    bare = body.data_cfg(cfg)
    arrays = np.zeros((1, 3), np.float32)
    return {"babble": pipeline.key("babble", bare), "extractor": pipeline.key("features", cfg),
            "features": pipeline.entry_key("features", cfg),
            **{s: pipeline.key(s, cfg) for s in ("body", "tools", "rungs", "ladder", "generate", "evaluate")},
            "executed": execute.outcome_key(select(bare, keyed("babble")), arrays, arrays[None], arrays[:, :2])}


@pytest.fixture(scope="module")
def cfg():
    return compose_config("scale=tiny", "stage=evaluate", "eval.methods=[plan,nearest,oracle,outcome_gp]")


@pytest.fixture(scope="module")
def before(cfg) -> dict[str, str]:
    return all_keys(cfg)  # the checkout's own tree


def keys_with_edit(cfg, tmp_path: Path, monkeypatch, module: str | None) -> dict[str, str]:
    """Every key, hashed from a copy of the tba tree in which `module` (None: nothing) is edited."""
    planted_edit(tmp_path, monkeypatch, module)
    return all_keys(cfg)


# (module edited, the first stage whose result it computes; "executed": motions run in the simulator)
PLANTED = [
    ("tba.sim.trajectory", "babble"),  # babbling's quintic legs (and every executed motion's)
    ("tba.features.autoencoder", "extractor"),
    ("tba.stages.features", "extractor"),  # the extractor's choice and the pixel readout
    ("tba.model.mtrnn", "body"),
    ("tba.stages.body", "body"),  # _train: the split, the scores
    ("tba.model.body_training", "body"),  # seeding, selection, fitting
    ("tba.model.body_scores", "body"),
    ("tba.model.fidelity", "body"),
    ("tba.model.pb_space", "tools"),
    ("tba.sim.goals", "generate"),
    ("tba.model.plan", "generate"),
    ("tba.evaluation.methods.outcome_gp", "generate"),  # a method module, imported by name only
    ("tba.model.outcome_gp", "generate"),
    ("tba.evaluation.scoring", "evaluate"),
]


@pytest.mark.parametrize("module,first", PLANTED)
def test_an_edit_to_code_a_stage_computes_with_moves_its_key_and_every_key_built_on_it(
        cfg, before, tmp_path, monkeypatch, module, first):
    after = keys_with_edit(cfg, tmp_path, monkeypatch, module)
    moved = {s for s in before if before[s] != after[s]}
    assert moved >= set(ORDER[ORDER.index(first):]), f"{module}: moved only {sorted(moved)}"
    assert not moved & set(ORDER[:ORDER.index(first)]), f"{module}: moved upstream keys {sorted(moved)}"
    if module == "tba.sim.trajectory":
        assert "executed" in moved  # tba.sim.physics imports it: the outcomes' key once missed it


@pytest.mark.parametrize("module", ["tba.report.claims", "tba.bench.density", "tba.reproduce", "tba.sweep"])
def test_an_edit_outside_every_closure_moves_no_key(cfg, before, tmp_path, monkeypatch, module):
    assert keys_with_edit(cfg, tmp_path, monkeypatch, module) == before
    assert keys_with_edit(cfg, tmp_path / "unedited", monkeypatch, None) == before  # a copied tree is the same code


def test_a_comment_or_a_docstring_edit_moves_no_key_and_a_changed_constant_moves_them(cfg, before, tmp_path,
                                                                                     monkeypatch):
    # the schema is in every closure: its comments carry measurements and change often
    planted_edit(tmp_path / "comment", monkeypatch, "tba.config", "\n# a measurement noted beside a setting\n")
    assert all_keys(cfg) == before
    text = '\n# a measurement\n\ndef _f():\n    """Said differently."""\n    return 1\n'
    planted_edit(tmp_path / "a", monkeypatch, "tba.config", text)
    keyed = all_keys(cfg)
    planted_edit(tmp_path / "b", monkeypatch, "tba.config", text.replace("Said differently.", "Said again.")
                 .replace("# a measurement", "# another measurement"))
    assert all_keys(cfg) == keyed
    planted_edit(tmp_path / "c", monkeypatch, "tba.config", text.replace("return 1", "return 2"))
    assert all(v != keyed[k] for k, v in all_keys(cfg).items())


def test_a_stage_key_does_not_hash_the_stages_built_on_it():
    # upstream stages never import downstream ones, so editing the DNN does not re-babble
    assert "tba.features.autoencoder" not in cache.closure(("tba.stages.babble",))
    assert "tba.stages.generate" not in cache.closure(("tba.stages.body",))
    assert not [m for m in cache.closure(("tba.stages.evaluate",)) if m.startswith(("tba.report", "tba.bench"))]


def test_every_setting_declares_the_cache_keys_it_enters_or_why_none():
    undeclared = [p for p, d in declarations().items() if not dataclasses.is_dataclass(d["type"])
                  and not d["key"] and not d["why"]]
    assert not undeclared, f"declare key=... or why=... for these in tba/config.py (setting()): {undeclared}"
    assert "extractor.dnn" in declarations()["features.eval_every"]["key"]  # it shapes the stored learning curve


# the base configs a setting's key tag is checked on: the extractor it belongs to selected
BASES = {"extractor.som": ("features=som",), "extractor.spatial": ("features=spatial",),
         "extractor.dnn.hf": ("features.optimizer=hf",)}
STAGE_OF_TAG = {s: s for s in stages.STAGES if s != "features"}  # a tag names its stage; extractor.* the features


def _changed(value):
    """Another value of the same type, or None where there is none simple (None, an empty list)."""
    if isinstance(value, bool):
        return not value
    if isinstance(value, Enum):
        return next(m for m in type(value) if m != value)
    if isinstance(value, int):
        return value + 1
    if isinstance(value, float):
        return value * 1.5 + 0.1
    if isinstance(value, str):
        return value + "_other"
    if isinstance(value, list) and value:  # the first number changed, or the last name dropped
        if isinstance(value[0], str):  # names (tools, methods): one fewer
            return value[:-1] if len(value) > 1 else None
        return [_changed(value[0]), *value[1:]]
    return None


@functools.lru_cache(maxsize=None)
def _base(extra: tuple[str, ...]):
    cfg = compose_config("scale=tiny", "stage=evaluate", "eval.methods=[plan,nearest,oracle,outcome_gp]", *extra)
    return cfg, _keys(cfg)


def _keys(cfg) -> dict[str, str]:
    # babble's key of the tools' data sets beside all_keys' (the body's own, which sets babble.motions)
    return {**all_keys(cfg), "babble": pipeline.key("babble", cfg)}


def _settings() -> list[str]:
    """Every leaf setting but the scene's and the tool's (their files' values: one of each)."""
    out = [p for p, d in declarations().items() if not dataclasses.is_dataclass(d["type"])
           and p.split(".")[0] not in ("scene", "tool")]
    return out + ["scene.object.mass", "tool.mass"]


def _one_of_each(paths: list[str]) -> list[str]:
    """The first setting of each declared key tag and of each reason for none (but those that
    enter a key indirectly, as their reason says)."""
    seen, out = set(), []
    for p in paths:
        d = declarations()[p]
        kind = d["key"][:1] or d["why"]
        if kind not in seen and not (d["why"] or "").startswith("enters"):
            seen.add(kind)
            out.append(p)
    return out


def _check(path: str) -> None:
    d = declarations()[path]
    tag = (d["key"] or ("",))[0]
    base, before = _base(next((v for k, v in BASES.items() if tag == k or tag.startswith(k + ".")), ()))
    got = OmegaConf.select(base, path, throw_on_missing=False)
    value = _changed(OmegaConf.to_container(got) if OmegaConf.is_config(got) else got)
    if value is None or (d["why"] or "").startswith("enters"):
        pytest.skip(f"{path}: no simple other value, or it enters a key indirectly (its reason says how)")
    edited = base.copy()
    OmegaConf.update(edited, path, value, force_add=False)
    after = _keys(edited)
    if d["key"]:
        stage = STAGE_OF_TAG.get(tag, "extractor")
        assert after[stage] != before[stage], f"{path} is declared key={tag!r} but {stage}'s key ignores it"
    else:
        assert after == before, f"{path} is declared {d['why']!r} but moves a cache key"


@pytest.mark.parametrize("path", _one_of_each(_settings()))
def test_a_setting_declared_in_a_key_moves_that_key_and_one_declared_in_none_moves_no_key(path):
    _check(path)


# a setting no key hashes itself, whose reason says where it enters one: "enters the body's key ..."
ENTERS = re.compile(r"enters (?:the )?(\w+?)(?:'s)? ")


@pytest.mark.parametrize("path", [p for p in _settings() if (declarations()[p]["why"] or "").startswith("enters")])
def test_a_setting_that_enters_a_key_indirectly_moves_the_key_its_reason_names(path):
    d = declarations()[path]
    base, before = _base(())
    got = OmegaConf.select(base, path, throw_on_missing=False)
    if d["type"] is str and got is None:
        pytest.skip(f"{path}: a file's path, unset here: no simple other value")
    # an unset count: one that differs from what the scale's babbling already gives
    value = 16 if got is None and d["type"] is int else _changed(OmegaConf.to_container(got) if OmegaConf.is_config(got) else got)
    edited = base.copy()
    OmegaConf.update(edited, path, value, force_add=False)
    after = _keys(edited)
    moved = [k for k in after if after[k] != before[k]]
    named = ENTERS.match(d["why"]).group(1)
    if named in after:
        assert named in moved, f"{path} is declared {d['why']!r} but {named}'s key ignores it (moved: {moved})"
    else:  # "enters the keys through ...": some key
        assert moved, f"{path} is declared {d['why']!r} but moves no key"


@pytest.mark.slow
@pytest.mark.parametrize("path", [p for p in _settings() if p not in _one_of_each(_settings())])
def test_every_other_setting_moves_the_keys_it_declares_and_no_other(path):
    _check(path)
