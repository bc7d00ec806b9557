"""Cache keys derive their code from the import closure of the module that computes each
stage: an edit to code a result depends on moves that stage's key and every key built on it;
an edit outside every closure moves none. Hashes only: no stage runs."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from tba import cache
from tba.config import KEYLESS
from tba.evaluation import execution
from tba.stages import babble, body, evaluate, features, generate, graph, tools

from tests.conftest import compose_config, planted_edit

ORDER = ["babble", "extractor", "features", "body", "tools", "generate", "evaluate"]


@graph.invocation  # one memo: each stage's config and key derived once, as in a run
def all_keys(cfg) -> dict[str, str]:
    bare = body.data_cfg(cfg)
    arrays = np.zeros((1, 3), np.float32)
    return {"babble": babble.cache_key(bare), "extractor": features.cache_key(cfg), "features": features.eval_key(cfg),
            "body": body.cache_key(cfg), "tools": tools.cache_key(cfg), "generate": generate.cache_key(cfg),
            "evaluate": evaluate.cache_key(cfg),
            "executed": execution.key(babble.cache_payload(bare), arrays, arrays[None], arrays[:, :2])}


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
        assert "executed" in moved  # tba.sim.physics imports it: execution's key once missed it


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


def test_every_setting_enters_a_cache_key_or_says_why_not():
    cfg = compose_config("scale=tiny")
    from tba.config import to_container

    def leaves(d, p=""):
        for k, v in d.items():
            yield from leaves(v, f"{p}{k}.") if isinstance(v, dict) else [p + k]

    keyed = (babble.KEY + body.KEY + features.KEY_DNN + features.KEY_SOM + features.KEY_SPATIAL
             + ["features.hf", "features.adam"] + tools.KEY + generate.KEY + evaluate.KEY)
    unkeyed = {s for s in leaves(to_container(cfg)) if not any(s == k or s.startswith(k + ".") for k in keyed)}
    assert unkeyed == set(KEYLESS), f"declare these in tba.config.KEYLESS or key them: {sorted(unkeyed ^ set(KEYLESS))}"
    assert "features.eval_every" not in KEYLESS  # it shapes the stored learning curve and spends the time budget
