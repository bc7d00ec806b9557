"""Screen a forward-model recipe on the real scene: one or more rungs of the ladder
(docs/method.md, "The forward-model ladder"), on the babbling in the cache, in minutes.

    python -m tba.bench.forward_model [--rung reference --rung position ...] [--tools bare,T]
                                      [--scale paper] [--seed 1] [overrides ...]

Each rung learns from the tools' training sequences (seed --seed) and is scored on their
held-out motions (eval.goal_seed's babbling), as the ladder stage scores it: the median final
object error on the motions that moved the object, its ratio to "the object stays", and the
median error on those that left it still. Overrides (Hydra: `mtrnn.fast=200 ladder.hidden=16`)
apply to every rung, so a recipe is screened by the same code the pipeline runs. The rungs
`readout` needs the features stage and `body` the tools stage (run, or found in the cache); the
others need only babbling. Choose recipes on a seed the project never reports (the default, 1).
"""

from __future__ import annotations

import argparse
import time

from tba import pipeline, progress
from tba.bench.planted_push import compose
from tba.evaluation import known, ladder
from tba.evaluation import rungs as image_free
from tba.features import readout
from tba.model import fit
from tba.sim.dataset import partition
from tba.stages import data as datasets


def climb(cfg, rungs: list[str], tools: list[str]) -> tuple[dict, dict]:
    """(ladder.* metrics of `rungs` and "stays" on `tools`, seconds per rung)."""
    babble = lambda c: pipeline.run("babble", c, quiet=True).arrays  # noqa: E731
    predicted, held, seconds = {}, {}, dict.fromkeys(rungs, 0.0)
    tr = pipeline.run("tools", cfg, quiet=True) if "body" in rungs else None  # readout needs the features only
    kn = known.with_new_tools(cfg, tr, tools, lambda t: babble(datasets.tool_cfg(cfg, t))) if tr else None
    feat = tr.body.features if tr else pipeline.run("features", cfg, quiet=True) if "readout" in rungs else None
    reader = readout.for_extractor(cfg, feat.extractor, feat.arrays)[0] if feat else None
    for t in tools:
        train, held[t] = babble(datasets.tool_cfg(cfg, t)), babble(datasets.heldout_cfg(cfg, t))
        seqs, _ = partition(train, cfg.split)
        predicted[t] = {"stays": image_free.stays(train, seqs, held[t], cfg)}
        for r in rungs:
            start = time.perf_counter()
            if r in image_free.IMAGE_FREE_RUNGS:
                predicted[t][r] = image_free.IMAGE_FREE_RUNGS[r](train, seqs, held[t], cfg)
            elif r == "readout":
                predicted[t][r] = ladder.read_final(feat.extractor, reader, held[t])
            else:
                predicted[t][r] = ladder.body_rungs(tr.model, feat.extractor, reader, kn.pb[t], held[t],
                                                    cfg.mtrnn.recognition_epochs, cfg.mtrnn.pb_lr)[r]
            seconds[r] += time.perf_counter() - start
    view = {t: ladder.in_view(datasets.heldout_cfg(cfg, t), held[t]) for t in tools}
    return ladder.metrics(ladder.table(predicted, held, view, cfg.ladder.moved_px, cfg.ladder.still_px)), seconds


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--rung", action="append", choices=[r for r in ladder.RUNGS if r != "stays"],
                    help="a rung to climb (repeatable; default: reference)")
    ap.add_argument("--tools", default="bare,T", help="comma-separated tools (default: bare,T)")
    ap.add_argument("--scale", default="paper")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("overrides", nargs="*", help="Hydra overrides for every rung (mtrnn.fast=200 ...)")
    args = ap.parse_args()
    cfg = compose([f"scale={args.scale}", f"seed={args.seed}", *args.overrides])
    rungs, tools = args.rung or ["reference"], args.tools.split(",")
    with fit.showing(progress.epochs):  # each rung's training, as a stage shows it
        m, seconds = climb(cfg, rungs, tools)
    print(f"forward-model ladder, seed {args.seed}, scale {args.scale}, {' '.join(args.overrides) or 'defaults'}: "
          f"final object error (px, median) on held-out motions that moved it (x stays) / left it still")
    print(f"{'rung':<10}" + "".join(f"{t + ' (' + str(int(m[f'ladder.motions.moved.{t}'])) + '/' + str(int(m[f'ladder.motions.still.{t}'])) + ')':>22}" for t in tools) + f"{'seconds':>9}")
    for r in ["stays", *rungs]:
        cells = "".join(f"{m[f'ladder.{r}.moved_px.{t}']:>9.2f} ({m[f'ladder.{r}.moved_x_stays.{t}']:.2f}x) {m[f'ladder.{r}.still_px.{t}']:>4.2f}"
                        for t in tools)
        print(f"{r:<10}{cells}{seconds.get(r, 0.0):>9.0f}")


if __name__ == "__main__":
    main()
