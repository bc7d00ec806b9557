"""The config of one tool's babbling, derived from a stage's config once per invocation."""

from __future__ import annotations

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
