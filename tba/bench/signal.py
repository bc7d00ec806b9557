"""Does the babbling data carry the tool signal? Measured before training anything on it.

    python -m tba.bench.signal                       # paper scale, all seven tools
    python -m tba.bench.signal --sequences 30 scene.object.pos=[0.55,-0.15] babble.object_spread=[0.05,0.05]

Babbles every tool with the same motions (any config override applies; nothing is cached
or logged) and prints, per tool, the share of sequences with contact, with a touch of the
tool's distinctive part, with the object moved >= 1 px, and kept by the "purposeful"
(contact) selection; the camera's cm per pixel and the tool's width in pixels; then, per
pair of tools, the share of identical motions whose final object position differs by more
than 1 px, and the mean squared difference of their images.
"""

from __future__ import annotations

import argparse
import time

import tba  # noqa: F401
from tba.bench.babble import ALL, compose
from tba.sim import babble, dataset, signal, visibility
from tba.sim.pool import make_pool


def measure(tools: list[str], overrides: list[str], workers: int) -> tuple[dict, dict, dict]:
    """(tool -> arrays, tool -> per-tool metrics, pair metrics) of babbling every tool."""
    data, per_tool = {}, {}
    pool = make_pool(workers) if workers > 1 else None
    try:
        for t in tools:
            cfg = compose(t, [*overrides, f"babble.workers={workers}"])
            arrays = babble.simulate(cfg, pool=pool)
            arrays.pop("seconds")
            data[t] = arrays
            m = dataset.summarize(arrays)
            m["purposeful"] = float(dataset.purposeful(arrays, cfg.babble.select_min_px).mean())
            per_tool[t] = {**m, **visibility.view(cfg)}
    finally:
        if pool is not None:
            pool.shutdown()
    return data, per_tool, signal.tool_signal(data)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--sequences", type=int, default=75, help="sequences per initial pose (paper: 75)")
    ap.add_argument("--tools", default=",".join(ALL))
    ap.add_argument("--workers", type=int, default=0, help="0 = one per core")
    ap.add_argument("overrides", nargs="*", help="config overrides, as on the tba command line")
    args = ap.parse_args()
    tools = args.tools.split(",")
    workers = args.workers or len(__import__("os").sched_getaffinity(0))
    start = time.perf_counter()
    data, per_tool, pairs = measure(tools, [f"babble.sequences_per_pose={args.sequences}", *args.overrides], workers)
    print(f"{len(tools)} tools x {len(next(iter(data.values()))['joints'])} sequences in "
          f"{time.perf_counter() - start:.0f} s; overrides: {' '.join(args.overrides) or 'none'}")
    print("| tool | contact | distinctive part | moved >= 1 px | purposeful | median shift px | cm/px | width px |")
    print("|---|---|---|---|---|---|---|---|")
    for t, m in per_tool.items():
        print(f"| {t} | {100 * m['babble.contact_fraction']:.0f} % | {100 * m['babble.distinctive_contact_fraction']:.0f} % "
              f"| {100 * m['babble.moved_fraction']:.0f} % | {100 * m['purposeful']:.0f} % "
              f"| {m['babble.median_displacement_px']:.1f} | {m['babble.cm_per_px']:.2f} "
              f"| {m.get('babble.tool_width_px', float('nan')):.1f} |")
    print()
    print(signal.table(pairs, tools))
    msd = {k.removeprefix("data.image_msd."): v for k, v in pairs.items() if k.startswith("data.image_msd.")}
    print("image msd: " + ", ".join(f"{k.replace('.', '-')} {v:.5f}" for k, v in msd.items()))


if __name__ == "__main__":
    main()
