"""Method `oracle`: the simulator itself as the model. On the first eval.oracle_goals_per_tool
goals of each tool, eval.oracle_candidates babbling-style motions are tried in the simulator
and the one whose object ends nearest the goal's is proposed: how well the babbling family
can reach a goal when the outcome is known exactly. Its proposals depend on the goal set
alone, so they are computed once per goal set (cache/oracle/KEY/) and shared by every
extractor, body and planner setting scored on it."""

from __future__ import annotations

import hashlib
import time
from dataclasses import dataclass

import numpy as np

from tba import artifacts, cache
from tba.config import NON_NEGATIVE, select, setting
from tba.evaluation import motions
from tba.evaluation.methods import Context, Goals, Method, Role
from tba.sim import execute

STAGE = "oracle"
VERSION = 2


@dataclass
class Settings:
    """eval.*: method oracle."""

    oracle_candidates: int = setting(16, NON_NEGATIVE, key="generate")  # babbling-style motions tried per goal
    oracle_goals_per_tool: int = setting(5, NON_NEGATIVE, key="generate")  # ... on this many goals of each tool


def key(cfg, g: Goals, sub: np.ndarray) -> str:
    """What the oracle's result depends on: the goals (starts, goal positions, episodes), the
    world they are in (scene, tool, babbling's physics) and its candidates."""
    goals = hashlib.sha256(b"".join(np.ascontiguousarray(x).tobytes() for x in (
        g.start_joints[sub], g.object_xy[sub], g.goal_px[sub], g.episode[sub]))).hexdigest()[:20]
    drawn = select(cfg, ["babble.pose_low", "babble.pose_high", "babble.random_poses", "babble.samples",
                         "babble.sample_period_s"])  # what the candidates are drawn from
    payload = {"candidates": cfg.eval.oracle_candidates, "seeds": g.seeds[sub].tolist(), "goals": goals,
               "candidate_babble": drawn, "world": g.world}
    return cache.key(STAGE, VERSION, payload, code=[__name__])


def best_motions(ctx: Context, g: Goals, sub: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """((S, T, J) the best candidate of each goal of `sub`, (S,) seconds per goal)."""
    cfg, n = ctx.cfg, ctx.cfg.eval.oracle_candidates
    t0 = time.perf_counter()
    cands = np.stack([motions.babbling_motions(cfg.babble, g.start_joints[r], n, np.random.default_rng(g.seeds[r]))
                      for r in sub])  # (S, N, T, J)
    jobs = [execute.Job(g.start_joints[r], s, g.object_xy[r], final_image=False) for r, c in zip(sub, cands) for s in c]
    outs = execute.execute(g.gc, jobs, ctx.pool(len(jobs)), label=f"oracle {g.tool}")
    px = np.array([o["final_px"] for o in outs]).reshape(len(sub), n, 2)
    best = np.linalg.norm(px - g.goal_px[sub, None], axis=-1).argmin(1)  # (S,)
    return cands[np.arange(len(sub)), best], np.full(len(sub), (time.perf_counter() - t0) / len(sub))


def propose(ctx: Context, g: Goals, name: str) -> dict:
    e, B = ctx.cfg.eval, len(g.x0)
    T, J = g.goal_joints.shape[1:]
    samples, seconds = np.full((B, T, J), np.nan, np.float32), np.full(B, np.nan)
    sub = np.arange(min(e.oracle_goals_per_tool, B))
    if e.oracle_candidates and len(sub):
        entry = cache.entry(ctx.cfg.paths.cache, STAGE, key(ctx.cfg, g, sub))
        path = entry / "oracle.npz"
        with cache.lock(entry):
            if not path.exists():
                best, sec = best_motions(ctx, g, sub)
                artifacts.save_arrays(path, {"samples": best, "seconds": sec}, {"tool": g.tool})
            got, _ = artifacts.load_arrays(path, "oracle result")
        samples[sub], seconds[sub] = got["samples"], got["seconds"]
    return {"samples": samples, "loss": np.full(B, np.nan), "steps": np.zeros(B, np.int64), "seconds": seconds,
            "sim_episodes": np.where(np.isfinite(seconds), e.oracle_candidates, 0)}


METHOD = Method("oracle", propose, uses_model=False, uses_simulator=True, role=Role.baseline, label="the oracle",
                defaults=("oracle",), settings={"eval": Settings})
