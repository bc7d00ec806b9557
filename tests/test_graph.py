"""The stage graph (tba/stages/graph.py): keys memoised per invocation, and unchanged by the
restructuring that introduced it."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

from tba import pipeline, stages, validate
from tba.stages.stage import Stage, Uncached
from tba.stages import graph
from tests.conftest import compose_config

# The keys of the tiny scale's upstream stages with their code hash held fixed: what each key
# hashes besides code (its config fields, its upstream keys and their order, its format
# version). A restructuring that moves code between modules changes the code hash
# (tests/test_cache_keys.py checks that part) but must change none of these; update them only
# with a change to what a stage's result depends on, and say so in the commit. Before the code
# hash became the import closure (issue #35) these were pinned with the code hash included.
# body and tools moved when mtrnn.input_noise, mtrnn.zero_cs0, mtrnn.object_weight and mtrnn.cs0_encoder entered
# the body's key (issue #36), and again when mtrnn.displacement and mtrnn.start_input did, and every key
# from the extractor on when features.adam.object_weight entered the DNN's (issue #46); body and tools
# again when mtrnn.cell did (issue #46); every key from the extractor on when `threads` entered them
# (issue #47: the thread count moves the numbers).
BEFORE = {"babble": "76c9444f621fb31ac961", "extractor": "90f2c6392844137b4e89", "features": "d8dd6df52e2576a61b6d",
          "body": "3336661a0d36d4b19b2a", "tools": "7318931f2be868fe6727"}


def test_upstream_keys_hash_the_same_settings_and_upstream_as_before(monkeypatch):
    from tba import cache

    monkeypatch.setattr(cache, "code_hash", lambda roots, package=None: "code")
    cfg = compose_config("scale=tiny", "stage=tools")
    got = {"babble": pipeline.key("babble", cfg), "extractor": pipeline.key("features", cfg),
           "features": pipeline.entry_key("features", cfg), "body": pipeline.key("body", cfg),
           "tools": pipeline.key("tools", cfg)}
    assert got == BEFORE


def test_within_an_invocation_a_key_is_computed_once_and_outside_every_time():
    cfg = compose_config("scale=tiny", "stage=tools")
    graph.computed.clear()
    pipeline.key("tools", cfg), pipeline.key("tools", cfg)
    outside = graph.computed["tools"]

    @graph.invocation
    def twice():
        return pipeline.key("tools", cfg), pipeline.key("tools", cfg), pipeline.key("body", cfg)

    graph.computed.clear()
    a, b, _ = twice()
    assert outside == 2 and a == b and graph.computed["tools"] == 1 and graph.computed["body"] == 1
    # another config object is another config: computed again, even inside
    graph.computed.clear()
    other = compose_config("scale=tiny", "stage=tools", "mtrnn.pb_epochs=7")
    assert graph.invocation(lambda: pipeline.key("tools", other))() != a


def test_one_key_asked_outside_a_run_derives_each_upstream_config_and_key_once_as_a_run_does():
    cfg = compose_config("scale=tiny", "stage=evaluate")
    graph.computed.clear()
    outside = pipeline.key("evaluate", cfg)
    once = dict(graph.computed)
    graph.computed.clear()
    assert graph.invocation(lambda: pipeline.key("evaluate", cfg))() == outside
    assert once == dict(graph.computed) and once["babble"] > 1  # the same work: each tool's babbling once


@pytest.mark.parametrize("stage", list(stages.STAGES))
def test_every_stage_declares_itself_and_reads_only_the_upstream_the_stage_list_gives_it(stage):
    assert set(stages.NAMED) <= set(stages.STAGES)  # every stage a user can name runs through the graph
    m = pipeline.spec(stage)
    assert m.name == stage
    if isinstance(m, Uncached):  # uncached (report): the runner only validates and calls it
        return
    assert isinstance(m, Stage)
    ins = pipeline.declared(stage, compose_config("scale=tiny", "stage=evaluate"))
    assert {s for s, _ in ins.values()} <= set(stages.STAGES[stage])


def test_a_stage_reading_an_upstream_the_stage_list_does_not_give_it_is_refused_by_name(monkeypatch):
    monkeypatch.setitem(stages.STAGES, "body", ("babble",))
    with pytest.raises(RuntimeError, match="stage body reads \\['features'\\]"):
        pipeline.declared("body", compose_config("scale=tiny", "stage=body"))


def test_the_runner_asks_a_stage_for_nothing_it_does_not_declare():
    # the contract is the Stage dataclass: no optional hook is found by looking at a module
    tree = ast.parse(Path(pipeline.__file__).read_text())
    assert not [n for n in ast.walk(tree) if isinstance(n, ast.Call) and getattr(n.func, "id", "") == "hasattr"]


def test_the_stages_that_plan_are_those_built_on_generate():
    assert [s for s in stages.STAGES if validate.plans(s)] == ["generate", "evaluate"]
    assert stages.closure("ladder") == ("babble", "features", "body", "tools", "rungs", "ladder")


def test_no_stage_module_imports_another_stage():
    for f in Path(graph.__file__).parent.glob("*.py"):
        tree = ast.parse(f.read_text())
        names = {n.module for n in ast.walk(tree) if isinstance(n, ast.ImportFrom) and n.module} | \
                {f"{n.module}.{a.name}" for n in ast.walk(tree) if isinstance(n, ast.ImportFrom) and n.module
                 for a in n.names}
        assert not {f"tba.stages.{s}" for s in stages.STAGES} & names, f.name


def test_only_the_first_call_of_an_invocation_is_its_outermost():
    seen = []

    @graph.invocation
    def call(depth: int) -> None:
        seen.append(graph.outermost())
        if depth:
            call(depth - 1)

    call(2)
    call(0)
    assert seen == [True, False, False, True] and not graph.outermost()


def test_a_run_validates_its_config_once_however_many_stages_it_loads(tiny_pipeline, monkeypatch):
    cfg, _ = tiny_pipeline
    calls = []
    monkeypatch.setattr(pipeline, "validate", lambda c: calls.append(c))
    pipeline.run("tools", cfg, quiet=True)  # tools, body, features and babble, all from the cache
    assert len(calls) == 1 and calls[0] is cfg
