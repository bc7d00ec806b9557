"""The configs of one tool's babbling, derived from a stage's config once per invocation: its
training babbling, and its held-out motions of the ladder (another seed's); and the world a
babbling config's episodes run in."""

from __future__ import annotations

from tba.config import select
from tba.schema import keyed
from tba.sim.tools import load_tool
from tba.stages import graph


def tool_cfg(cfg, name: str, key: str = "tool"):
    """cfg with `tool` set to tool `name` (cfg.tool itself when it is that tool, overrides kept)."""
    def make():
        c = cfg.copy()
        if cfg.tool.name != name:
            c.tool = load_tool(name, key)
        return c

    return graph.memo("tool_cfg", cfg, make, name)  # shared within an invocation: copy it to change it


def world(gc) -> dict:
    """What the world a babbling config's episodes run in is: the babble stage's key payload of
    it (scene, tool, physics), which keys outcomes shared across methods and goal sets."""
    return select(gc, keyed("babble"))


def heldout_cfg(cfg, tool: str):
    """The babbling config of `tool`'s held-out motions: the training protocol with
    eval.goal_seed (the goal sets' babbling without eval's offsets, poses or spread)."""
    def make():
        c = tool_cfg(cfg, tool, "ladder.tools").copy()
        c.seed, c.eval.goal_seed = cfg.eval.goal_seed, cfg.seed  # the two still differ where validated
        if cfg.ladder.heldout_per_pose is not None:
            c.babble.sequences_per_pose = cfg.ladder.heldout_per_pose
        return c

    return graph.memo("ladder_heldout_cfg", cfg, make, tool)
