"""How densely must babbling cover the motions for a forward model to place the object?

    python -m tba.bench.density                          # paper scale, all seven tools, 100 goals each
    python -m tba.bench.density --tools T,L --goals 60 --seed 1 --amounts 150,600,2400,9600

Measured in the simulator, before any model (nothing is cached or logged). For each tool's goal
episodes (the evaluation's goal set for --seed, drawn as `tba stage=evaluate` draws it):

- how far the object's final position moves when the goal motion's via-poses are perturbed by
  sigma radians (Gaussian, every via-pose coordinate): the outcome's sensitivity to the motion;
- the nearest training motion (RMS over the via-pose coordinates, from the same initial pose)
  among the first N babbling motions of the training seed, for each N of --amounts, executed
  from the goal's start pose and object start: how far its outcome lands from the goal motion's.

The second is what a forward model that recalls its nearest training motion's outcome would
miss the goal motion's outcome by, with the object start given exactly, at each babbling
amount. Third, a model that interpolates instead of recalling: the Gaussian-process outcome
model (tba/model/outcome_gp.py) fitted on --gp-motions training motions as babbled (their own
object starts and recorded outcomes), its prediction of each goal motion's outcome, and the
success of planning through it (the candidate whose predicted object lands nearest the goal,
executed), with the object's start and goal pixels given: perception idealised, the model
and the planner not. Beside each: the object staying where it started.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from tba.bench.babble import ALL, compose
from tba.config import ConfigError
from tba.evaluation import motions
from tba.sim import babble as sim_babble
from tba.model import outcome_gp
from tba.sim import execute, goals
from tba.evaluation.proposals import goal_config as goal_cfg


def outcomes(gc, start_poses: np.ndarray, object_xy: np.ndarray, via: np.ndarray, pool) -> np.ndarray:
    """(B, 2) final object pixel of each motion from start_poses (B, J) through via (B, P, J)."""
    samples = motions.through_poses(gc.babble, start_poses, via)
    jobs = [execute.Job(start_poses[g], samples[g], object_xy[g], final_image=False) for g in range(len(samples))]
    return np.array([o["final_px"] for o in execute.execute(gc, jobs, pool)])


def nearest_motion(via: np.ndarray, pose: np.ndarray, train_via: np.ndarray, train_pose: np.ndarray) -> tuple:
    """(index (B,), RMS distance (B,) rad) of each motion's nearest training motion by via-poses,
    among those from the same initial pose."""
    flat = lambda v: v.reshape(len(v), -1)  # noqa: E731  (N, P * J)
    near = motions.nearest(flat(train_via), flat(via), 1, pose[:, None] == train_pose[None])[:, 0]
    return near, np.sqrt(((via - train_via[near]) ** 2).mean((1, 2)))


def training_config(cfg, n: int):
    """cfg babbling n motions with the training seed, shared evenly among the initial poses
    (the first motions of each pose are those of any smaller amount)."""
    out = cfg.copy()
    out.babble.sequences_per_pose = -(-n // len(cfg.babble.initial_poses))
    return out


def gp_figures(cfg, gc, goal: dict, motions_n: int, candidates: int, pool, rng: np.random.Generator,
               std_weights: tuple = (0.0,)) -> dict:
    """The GP outcome model (tba/model/outcome_gp.py) fitted per initial pose on `motions_n`
    training motions as babbled (each with its own object start and recorded outcome):
    {"fidelity": (B,) px its prediction of each goal motion's outcome misses by,
     "plan": {w: (B,) px the executed outcome of the candidate it picks misses the goal by}}, the
    candidate scored with each posterior-variance weight w of std_weights (outcome_gp.best) among
    the same draw.
    The object's start and goal positions are given (the recorded pixels: perception idealised)."""
    tc = training_config(cfg, motions_n)
    train = sim_babble.simulate(tc, pool=pool)
    tp, tpose, txy = sim_babble.plan(tc)
    disp = train["object_px"][:, -1] - train["object_px"][:, 0]
    tstart, gstart = outcome_gp.START_SCALE * txy, outcome_gp.START_SCALE * goal["xy"]  # in the joints' scale
    low, high = np.array(cfg.babble.pose_low, float), np.array(cfg.babble.pose_high, float)
    fidelity, chosen = np.zeros(len(goal["pose"])), {w: np.zeros_like(goal["via"]) for w in std_weights}
    for p in np.unique(goal["pose"]):
        model = outcome_gp.fit(tp[tpose == p, 1:], tstart[tpose == p], disp[tpose == p], cfg.seed)
        rows = np.flatnonzero(goal["pose"] == p)
        own = goal["start_px"][rows] + outcome_gp.predict(model, goal["via"][rows], gstart[rows])
        fidelity[rows] = np.linalg.norm(own - goal["base"][rows], axis=1)
        for g in rows:
            cand = rng.uniform(low, high, size=(candidates, *goal["via"].shape[1:]))  # babbling-style via-poses
            target = goal["goal_px"][g] - goal["start_px"][g]
            for w in std_weights:
                chosen[w][g] = cand[outcome_gp.best(model, cand, np.repeat(gstart[g:g + 1], candidates, 0), target,
                                                    std_weight=w)[0]]
    executed = {w: outcomes(gc, goal["start"], goal["xy"], c, pool) for w, c in chosen.items()}
    return {"fidelity": fidelity, "plan": {w: np.linalg.norm(e - goal["goal_px"], axis=1) for w, e in executed.items()}}


def measure(cfg, sigmas: list[float], amounts: list[int], pool, rng: np.random.Generator,
            gp_motions: int = 0, gp_candidates: int = 512, gp_std_weights: tuple = (0.0,)) -> dict:
    """One tool's figures: {"goals", "stays", "replay", "sigma": {s: shifts}, "amount": {n: (dist, miss)}}
    and, with gp_motions, "gp" (gp_figures)."""
    if len(cfg.eval.initial_poses):
        raise ConfigError("the density probe compares goal motions with training motions from the same initial "
                          "pose: leave eval.initial_poses empty (the trained poses)")
    arrays, idx, _ = goals.goal_episodes(cfg, lambda c: sim_babble.simulate(c, pool=pool))
    gc = goal_cfg(cfg, arrays)
    points, pose, xy = (a[idx] for a in sim_babble.plan(gc))  # (B, P + 1, J), (B,), (B, 2)
    start, via = points[:, 0], points[:, 1:]
    base = outcomes(gc, start, xy, via, pool)
    out = {"goals": len(idx), "stays": np.linalg.norm(arrays["object_px"][idx, 0] - base, axis=1),
           "replay": np.linalg.norm(arrays["object_px"][idx, -1] - base, axis=1), "sigma": {}, "amount": {}}
    for s in sigmas:
        moved = outcomes(gc, start, xy, via + s * rng.standard_normal(via.shape), pool)
        out["sigma"][s] = np.linalg.norm(moved - base, axis=1)
    for n in amounts:
        tp, tpose, _ = sim_babble.plan(training_config(cfg, n))
        near, dist = nearest_motion(via, pose, tp[:, 1:], tpose)
        out["amount"][n] = (dist, np.linalg.norm(outcomes(gc, start, xy, tp[near, 1:], pool) - base, axis=1))
    if gp_motions:
        goal = {"pose": pose, "via": via, "xy": xy, "start": start, "base": base,
                "start_px": arrays["object_px"][idx, 0], "goal_px": arrays["object_px"][idx, -1]}
        out["gp"] = gp_figures(cfg, gc, goal, gp_motions, gp_candidates, pool, rng, gp_std_weights)
    return out


def _median(x: np.ndarray) -> str:
    return f"{np.median(x):.2f}"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--tools", default=",".join(ALL))
    ap.add_argument("--goals", type=int, default=100, help="goals per tool (paper scale: 100)")
    ap.add_argument("--seed", type=int, default=0, help="training seed; the goals are those of its evaluation")
    ap.add_argument("--sigmas", default="0.03,0.1,0.2,0.4", help="via-pose perturbations, radians (\"\": none)")
    ap.add_argument("--amounts", default="150,600,2400,9600", help="training motions per tool (paper: 150; \"\": none)")
    ap.add_argument("--gp-motions", type=int, default=150, help="training motions of the GP outcome model (0: none)")
    ap.add_argument("--gp-candidates", type=int, default=512, help="babbling-style candidates the GP planner scores")
    ap.add_argument("--gp-std-weights", default="0,1", help="posterior-variance weights of the GP planner's score, "
                    "each scored on the same candidates (tba.model.outcome_gp.best)")
    ap.add_argument("overrides", nargs="*", help="config overrides, as on the tba command line")
    args = ap.parse_args()
    sigmas = [float(s) for s in args.sigmas.split(",") if s]  # "": none
    amounts = [int(n) for n in args.amounts.split(",") if n]
    weights = tuple(float(w) for w in args.gp_std_weights.split(","))
    start = time.perf_counter()
    rows = {}
    for t in args.tools.split(","):
        cfg = compose(t, [f"seed={args.seed}", f"eval.goals_per_tool={args.goals}", *args.overrides])
        with execute.pool_on_demand(cfg) as pool_for:
            rows[t] = measure(cfg, sigmas, amounts, pool_for(1_000), np.random.default_rng([args.seed, 17]),
                              args.gp_motions, args.gp_candidates, weights)
    print(f"seed {args.seed}, {time.perf_counter() - start:.0f} s; medians over each tool's goals, px "
          f"(replaying the goal motion: {max(np.median(r['replay']) for r in rows.values()):.2f} px at most)")
    print("| tool | goals | object stays | " + " | ".join(f"via-poses +- {s} rad" for s in sigmas) + " |")
    print("|---|---|---|" + "---|" * len(sigmas))
    for t, r in rows.items():
        print(f"| {t} | {r['goals']} | {_median(r['stays'])} | " + " | ".join(_median(r["sigma"][s]) for s in sigmas) + " |")
    print("\nnearest training motion: RMS via-pose distance (rad) / its outcome's miss (px) / share within 2 px")
    print("| tool | " + " | ".join(f"{n} motions" for n in amounts) + " |")
    print("|---|" + "---|" * len(amounts))
    for t, r in rows.items():
        cells = [f"{_median(d)} / {_median(m)} / {np.mean(m <= 2):.0%}" for d, m in (r["amount"][n] for n in amounts)]
        print(f"| {t} | " + " | ".join(cells) + " |")
    if args.gp_motions:
        print(f"\nGP outcome model on {args.gp_motions} motions as babbled (object start and goal pixels given): "
              f"its prediction of the goal motion's outcome, median px / within 2 px; planning through it "
              f"({args.gp_candidates} candidates), executed: within 2 / 4 px, median px")
        print("| tool | fidelity | std weight | plan within 2 px | within 4 px | median |")
        print("|---|---|---|---|---|---|")
        for t, r in rows.items():
            f = r["gp"]["fidelity"]
            for w, e in r["gp"]["plan"].items():
                print(f"| {t} | {_median(f)} / {np.mean(f <= 2):.0%} | {w:g} | {np.mean(e <= 2):.0%} | "
                      f"{np.mean(e <= 4):.0%} | {_median(e)} |")


if __name__ == "__main__":
    main()
