"""The stage graph (tba/stages/graph.py): keys memoised per invocation, and unchanged by the
restructuring that introduced it."""

from __future__ import annotations

import pytest

from tba.stages import babble, body, features, graph, tools

from tests.conftest import compose_config

# The keys of the tiny scale's upstream stages as computed before the stages were restructured
# into the method registry and the graph (commit 505c9b4): the restructuring changed none of
# their computations, so none of their cached results. One deliberate exception: the tools
# stage's PB phases moved from its (unhashed) stage module into tba/model/pb_phases.py and
# pb_space.py, which its key now hashes (was bb73a5bd4f508cff444c; same arrays). Update these
# only with a change to the code a stage hashes, and say so in the commit. Since: the spatial
# extractor, residual feature units and the tuned tools phase entered the hashed modules
# (extractor e817f021..., features a7d143d6..., body f3d5b6d2..., tools 8220e95a... before);
# the defaults' arrays are bit-identical (extractor parameters, W, V, PB, Cs(0) at tiny scale).
# Then the tools stage's decomposition of what PB explains (tools a1bc5022... before; it only
# adds metrics: the stored PB, V and Cs(0) are unchanged). Then mtrnn.pb_per and the tools
# stage's forward-model fidelity (body 78c3daa5..., tools 7a4965fd... before: the fit loop
# learnt to index a shared PB table, the tools stage hashes fidelity.py and the readout; the
# defaults' W, b, V, PB and Cs(0) are bit-identical at tiny scale and the body at paper scale).
BEFORE = {"babble": "d55b7969cbf14bb4f4c6", "extractor": "d1638b77001dd8161dfe", "features": "f15b446b8d87d4bfa59d",
          "body": "17f13036669c08176aa7", "tools": "de53ca9ed095c4474005"}


def test_upstream_keys_are_those_computed_before_the_restructuring():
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
    from tba.stages import STAGES

    assert set(graph.UPSTREAM) == set(STAGES) and set(graph.UPSTREAM[stage]) <= set(STAGES)
