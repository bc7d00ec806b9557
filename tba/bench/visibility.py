"""Does the camera see where a goal's object went? Measured on goal babbling, before any
goal set is built on it.

    python -m tba.bench.visibility                     # paper scale, seed 7, all seven tools
    python -m tba.bench.visibility --episodes 300 seed=3

Babbles each tool by the goal protocol (eval.goal_seed; nothing cached or logged) and prints,
per tool, among the episodes whose object moved at least eval.min_displacement_px: how many
start or end outside the frame (its centre, and by the object's radius), and the share of
the object's silhouette the camera sees at the end (tba/sim/visibility.py), under 0.5 and
0.9, with its lowest quantiles; the start's least seen share beside it.
"""

from __future__ import annotations

import argparse

import numpy as np

import tba  # noqa: F401
from tba.bench.babble import ALL, compose
from tba.sim import babble, dataset, goals, visibility


def measure(cfg) -> dict:
    """One tool's visibility figures on its goal babbling."""
    gc = goals.goal_config(cfg, -(-cfg.eval.goals_per_tool // len(cfg.babble.initial_poses)))
    a = babble.simulate(gc)
    px, cam = a["object_px"], cfg.scene.camera
    rows = np.flatnonzero(dataset.displacement_px(a) >= cfg.eval.min_displacement_px)
    r = visibility.object_radius_px(gc)
    inside = lambda p, m: visibility.in_frame(p, cam.width, cam.height, m)  # noqa: E731
    end_in = inside(px[rows, -1], r)
    seen = visibility.seen_fraction(gc, a, rows[end_in])
    return {"episodes": len(px), "moved": len(rows), "radius_px": r,
            "start_out": int(np.sum(~inside(px[rows, 0], r))), "end_out_centre": int(np.sum(~inside(px[rows, -1], 0))),
            "end_out_radius": int(np.sum(~end_in)), "seen_below_0.5": int(np.sum(seen < 0.5)),
            "seen_below_0.9": int(np.sum(seen < 0.9)), "seen_quantiles": np.quantile(seen, [0, 0.02, 0.05, 0.1]),
            "start_seen_min": float(visibility.seen_fraction(gc, a, rows, sample=0).min())}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--episodes", type=int, default=300, help="goal episodes babbled per tool")
    ap.add_argument("--tools", default=",".join(ALL))
    ap.add_argument("overrides", nargs="*", help="config overrides, as on the tba command line (default seed=7)")
    args = ap.parse_args()
    print("| tool | episodes | moved | start out | end out (centre) | end out (radius) | seen < 0.5 | seen < 0.9 "
          "| seen at q0 / 2 / 5 / 10 % | start seen, least |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for t in args.tools.split(","):
        cfg = compose(t, ["seed=7", f"eval.goals_per_tool={args.episodes}", *args.overrides])
        m = measure(cfg)
        q = " / ".join(f"{v:.2f}" for v in m["seen_quantiles"])
        print(f"| {t} | {m['episodes']} | {m['moved']} | {m['start_out']} | {m['end_out_centre']} "
              f"| {m['end_out_radius']} | {m['seen_below_0.5']} | {m['seen_below_0.9']} | {q} "
              f"| {m['start_seen_min']:.2f} |", flush=True)
    print(f"object radius {m['radius_px']:.2f} px; seen shares of the episodes whose object ends inside by its radius")


if __name__ == "__main__":
    main()
