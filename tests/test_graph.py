"""The stage graph (tba/stages/graph.py): keys memoised per invocation, and unchanged by the
restructuring that introduced it."""

from __future__ import annotations

import pytest

from tba.stages import babble, body, features, graph, tools

from tests.conftest import compose_config

# The keys of the tiny scale's upstream stages with their code hash held fixed: what each key
# hashes besides code (its config fields, its upstream keys and their order, its format
# version). A restructuring that moves code between modules changes the code hash
# (tests/test_cache_keys.py checks that part) but must change none of these; update them only
# with a change to what a stage's result depends on, and say so in the commit. Before the code
# hash became the import closure (issue #35) these were pinned with the code hash included.
# body and tools moved when mtrnn.input_noise, mtrnn.zero_cs0, mtrnn.object_weight and mtrnn.cs0_encoder entered
# the body's key (issue #36).
BEFORE = {"babble": "76c9444f621fb31ac961", "extractor": "257a7190da5a81f02aa4", "features": "53ca879f6a5ef3de3986",
          "body": "6d1818ff0724f5dfbf7e", "tools": "9c3730cbb2d1d40f2fb5"}


def test_upstream_keys_hash_the_same_settings_and_upstream_as_before(monkeypatch):
    from tba import cache

    monkeypatch.setattr(cache, "code_hash", lambda roots, package=None: "code")
    cfg = compose_config("scale=tiny", "stage=tools")
    got = {"babble": babble.cache_key(cfg), "extractor": features.cache_key(cfg), "features": features.eval_key(cfg),
           "body": body.cache_key(cfg), "tools": tools.cache_key(cfg)}
    assert got == BEFORE


def test_within_an_invocation_a_key_is_computed_once_and_outside_every_time():
    cfg = compose_config("scale=tiny", "stage=tools")
    graph.computed.clear()
    tools.cache_key(cfg), tools.cache_key(cfg)
    outside = graph.computed["tools"]

    @graph.invocation
    def twice():
        return tools.cache_key(cfg), tools.cache_key(cfg), body.cache_key(cfg)

    graph.computed.clear()
    a, b, _ = twice()
    assert outside == 2 and a == b and graph.computed["tools"] == 1 and graph.computed["body"] == 1
    # another config object is another config: computed again, even inside
    graph.computed.clear()
    other = compose_config("scale=tiny", "stage=tools", "mtrnn.pb_epochs=7")
    assert graph.invocation(lambda: tools.cache_key(other))() != a


@pytest.mark.parametrize("stage", sorted(graph.UPSTREAM))
def test_every_stage_is_in_the_graph_and_its_upstream_are_stages(stage):
    from tba.config import STAGES

    assert set(graph.UPSTREAM) == set(STAGES) and set(graph.UPSTREAM[stage]) <= set(STAGES)
