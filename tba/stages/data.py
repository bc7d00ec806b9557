"""The babbling data sets a stage needs, one per tool: each tool's config, and its data run or
read from the babble stage's cache (several tools babbled on one shared worker pool)."""

from __future__ import annotations

from typing import Optional

from tba import cache
from tba.sim import pool as sim_pool
from tba.sim.tools import load_tool
from tba.stages import babble as babble_stage
from tba.stages import graph


def tool_cfg(cfg, name: str, key: str = "tool"):
    """cfg with `tool` set to tool `name` (cfg.tool itself when it is that tool, overrides kept)."""
    def make():
        c = cfg.copy()
        if cfg.tool.name != name:
            c.tool = load_tool(name, key)
        return c

    return graph.memo("tool_cfg", cfg, make, name)  # shared within an invocation: copy it to change it


def babble_all(cfg, names: list[str], parent: Optional[str], key: str = "features.tools") -> dict:
    """Run or reuse babbling for each tool, sharing one worker pool among those not cached."""
    results, pool = {}, None
    try:
        for name in names:
            c = tool_cfg(cfg, name, key)
            entry = cache.entry(cfg.paths.cache, babble_stage.STAGE, babble_stage.cache_key(c))
            if pool is None and not (entry / "dataset.npz").exists() and sim_pool.worker_count(c.babble) > 1:
                pool = sim_pool.make_pool(sim_pool.worker_count(c.babble))
            results[name] = babble_stage.run(c, pool=pool, quiet=True, parent=parent)
    finally:
        if pool is not None:
            pool.shutdown()
    return results


def load_data(cfg, names: list[str], parent: Optional[str], key: str = "features.tools") -> dict:
    """Each tool's cached data set, babbling (as nested runs) only those not in the cache."""
    data = {t: babble_stage.load(tool_cfg(cfg, t, key)) for t in names}
    missing = [t for t, r in data.items() if r is None]
    return {**data, **babble_all(cfg, missing, parent, key)} if missing else data
