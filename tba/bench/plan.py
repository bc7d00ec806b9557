"""Goal-image planning against random shooting, side by side on the same goals.

    python -m tba.bench.plan [--scale quick] [--tool T] [--goals 100] [--budgets 1,3,10]

Uses (runs or reuses) the pipeline of the given scale, babbles the tool's goal set, then
prints, for one batch of goals: seconds and model rollout-steps per goal of the BPTT planner
and of random shooting at several multiples of the planner's rollout-steps, each executed in
the simulator and scored at R = 2 and 4 px; the smallest shooting budget that matches the
planner's success; and the planner's cost against a plain closed-loop forward pass of the
same batch (B goals x K restarts).
"""

from __future__ import annotations

import argparse
import time

import numpy as np
import torch

import tba  # noqa: F401
from tba import pipeline
from tba.evaluation import known
from tba.model import teacher


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--scale", default="quick")
    ap.add_argument("--tool", default="T")
    ap.add_argument("--goals", type=int, default=100)
    ap.add_argument("--budgets", default="1,3,10", help="random-shooting budgets, multiples of the planner's")
    ap.add_argument("overrides", nargs="*", help="config overrides, e.g. plan.iterations=100")
    args = ap.parse_args()

    from hydra import compose, initialize_config_dir

    from tba.cli import CONF_DIR
    from tba.schema import register_configs
    from tba.evaluation import motions, proposals
    from tba.evaluation.methods import paper, shoot
    from tba.sim import execute, goals
    from tba.stages.data import tool_cfg

    register_configs()
    with initialize_config_dir(config_dir=CONF_DIR, version_base="1.3"):
        cfg = compose("config", overrides=[f"scale={args.scale}", f"tool={args.tool}",
                                           f"eval.goals_per_tool={args.goals}", *args.overrides])
    tr = pipeline.run("tools", cfg, quiet=True)
    kn = known.with_new_tools(cfg, tr, [args.tool],
                              lambda t: pipeline.run("babble", tool_cfg(cfg, t), quiet=True).arrays)
    arrays, idx, _ = goals.goal_episodes(cfg, lambda c: pipeline.run("babble", c, quiet=True).arrays)
    gc = proposals.goal_config(cfg, arrays)
    from tba.sim import babble as sim_babble

    starts = sim_babble.plan(gc)[2][idx]
    ex = tr.body.features.extractor
    x = teacher.make(ex, arrays, idx).numpy()
    x0, goal_f, q0 = x[:, 0], x[:, -1, :ex.n_features], arrays["joints"][idx, 0]
    goal_px = arrays["object_px"][idx, -1]
    B, T, K = len(idx), cfg.babble.samples, cfg.plan.restarts

    def success(samples: np.ndarray) -> tuple[float, float]:
        jobs = [execute.Job(q0[g], samples[g], starts[g], final_image=False) for g in range(B)]
        with execute.pool_on_demand(cfg) as pool_for:
            px = np.array([o["final_px"] for o in execute.execute(gc, jobs, pool_for(len(jobs)))])
        err = np.linalg.norm(px - goal_px, axis=1)
        return float(np.mean(err <= 2)), float(np.mean(err <= 4))

    t0 = time.perf_counter()
    planned = paper.plan_goals(cfg, tr.model, kn, args.tool, x0, goal_f, q0)
    plan_s = time.perf_counter() - t0
    steps = int(planned["steps"][0])
    rows = [("BPTT planner", steps, plan_s / B, *success(planned["samples"]))]
    seeds = motions.candidate_seeds(cfg.eval.goal_seed, 0, idx)
    for mult in (int(b) for b in args.budgets.split(",")):
        n = max(1, mult * steps // (T - 1))
        s, _, sec = shoot.shoot_goals(cfg, tr.model, kn, args.tool, x0, goal_f, q0, n, seeds)
        rows.append((f"random shooting {shoot.name_of(mult)} ({n} motions)", n * (T - 1), float(sec.mean()),
                     *success(s)))

    # the planner's cost over a plain closed-loop forward pass of the same B x K rows
    model = tr.model
    first = torch.from_numpy(np.tile(x0, (K, 1)))[:, None]
    cs0 = torch.zeros(K * B, model.sizes.slow)
    pb = torch.zeros(K * B, model.sizes.pb)
    with torch.no_grad():
        model(first, cs0, pb, 1.0, T - 1)
        t0 = time.perf_counter()
        for _ in range(10):
            model(first, cs0, pb, 1.0, T - 1)
        forward_s = (time.perf_counter() - t0) / 10
    iterations = max(1, cfg.plan.iterations)

    print(f"{args.tool}: {B} goals ({args.scale} scale), {K} restarts x {cfg.plan.iterations} iterations, "
          f"{torch.get_num_threads()} threads")
    print(f"  {'method':<44} {'rollout-steps/goal':>18} {'s/goal':>8} {'R=2 px':>7} {'R=4 px':>7}")
    for name, st, sec, s2, s4 in rows:
        print(f"  {name:<44} {st:>18,d} {sec:>8.3f} {100 * s2:>6.0f}% {100 * s4:>6.0f}%")
    plan_s2 = rows[0][3]
    match = [r for r in rows[1:] if r[3] >= plan_s2]
    if match:
        print(f"  random shooting matches the planner's R=2 px success at {match[0][1] / steps:.1f}x its rollout-steps")
    else:
        print(f"  no shooting budget tried (up to {rows[-1][1] / steps:.0f}x the planner's rollout-steps) "
              f"matches the planner's R=2 px success")
    per_iter = plan_s / iterations
    print(f"  closed-loop forward of {K * B} rows x {T - 1} steps: {forward_s * 1000:.1f} ms; one planner iteration "
          f"(forward + backward + Adam): {per_iter * 1000:.1f} ms = {per_iter / forward_s:.1f}x the forward pass")


if __name__ == "__main__":
    main()
