"""`make reproduce`: every paper experiment for each seed, then the report.

    python -m tba.reproduce                       # seeds 0,1,2 at paper scale, report 'paper'
    python -m tba.reproduce --seeds 0 scale=tiny  # any trailing overrides go to every job

One seed is one pass through the jobs of SWEEPS (the experiments of conf/experiment/):
the whole pipeline, babbling included, is replicated per seed, and within a seed every
stage is computed once and reused from the cache. A seed runs FIRST alone, then the QUEUE's
jobs, each taken by the first of two workers to be free (`--workers 1`: one after the other).
Progress is a line per job (the sweeps' own `[sweep]` lines) and per seed; the per-stage wall
and CPU times land in MLflow, where the report reads them.
"""

from __future__ import annotations

import argparse
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

from tba.sweep import clock

SWEEPS_DIR = Path(__file__).resolve().parent.parent / "sweeps"
SWEEPS = ("dnn_vs_som", "paper_dnn")
TBA = [sys.executable, "-m", "tba.cli"]  # this interpreter's tba, whatever PATH holds
# A job is (sweep, overrides narrowing it); tests/test_reproduce.py checks that FIRST and QUEUE
# run every job of SWEEPS once. FIRST is the DNN extractor, alone: its large matrix products
# use both cores. The rest is MTRNN work bound by per-step overhead, where a second thread
# gains 7-20 % (measured, B = 150-600): two workers of one thread each nearly double it. A job
# is one experiment, taken by whichever worker is free, longest first, so that no fixed lane
# of several experiments idles beside another's remainder. A job that needs a stage the other
# worker is computing waits on its cache lock: the PB experiments come after the DNN body
# they read, fig23 (fig17's DNN evaluation under its own name, a cache hit) last. Measured on seed 0 (8b15b11, two
# fixed lanes): fig17's DNN chain and then fig18_22 were 47 of the 57 minutes, which no order
# of these jobs shortens; the other lane ended 6 minutes earlier.
FIRST = (("dnn_vs_som", ("experiment=fig10_12", "features=dnn")),)
QUEUE = (
    ("dnn_vs_som", ("experiment=fig17", "features=dnn")),
    ("dnn_vs_som", ("experiment=fig10_12", "features=som")),
    ("dnn_vs_som", ("experiment=fig17", "features=som")),
    ("paper_dnn", ("experiment=fig18_22",)),
    ("paper_dnn", ("experiment=fig14",)),
    ("paper_dnn", ("experiment=fig13",)),
    ("paper_dnn", ("experiment=fig15_16",)),
    ("paper_dnn", ("experiment=fig23",)),
)


def command(job: tuple[str, tuple[str, ...]], seed: int, overrides: list[str]) -> list[str]:
    sweep, narrowing = job
    return [*TBA, "-m", "--config-dir", str(SWEEPS_DIR), "--config-name", sweep,
            *narrowing, f"seed={seed}", *overrides]


def run_all(commands: list[list[str]], workers: int, threads: int | None) -> None:
    """The commands in order, `workers` at a time, each started as a worker frees; the first
    failure stops the rest. A SIGTERM to the reproduction goes to every running sweep, which
    closes its runs KILLED."""
    env = dict(os.environ, **({"OMP_NUM_THREADS": str(threads)} if threads else {}))
    todo = list(commands)
    running: list[subprocess.Popen] = []

    previous = signal.signal(signal.SIGTERM, lambda signum, frame: [c.send_signal(signum) for c in running])
    try:
        while todo or running:
            while todo and len(running) < workers:
                running.append(subprocess.Popen(todo.pop(0), stdin=subprocess.DEVNULL, env=env))
            for child in list(running):
                code = child.poll()
                if code is None:
                    continue
                running.remove(child)
                if code != 0:
                    for other in running:
                        other.send_signal(signal.SIGTERM)
                    for other in running:
                        other.wait()
                    raise SystemExit(f"[reproduce] failed (exit {code}): {' '.join(child.args[2:])}")
            time.sleep(0.5)
    finally:
        signal.signal(signal.SIGTERM, previous)


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seeds", default="0,1,2", help="comma-separated seeds (independent replicates)")
    ap.add_argument("--name", default="paper", help="the report: reports/NAME/")
    ap.add_argument("--no-report", action="store_true", help="run the experiments only")
    ap.add_argument("--workers", type=int, choices=(1, 2), default=2,
                    help="2: after the DNN features, two jobs at a time of one thread each; 1: one job at a time")
    ap.add_argument("overrides", nargs="*", help="Hydra overrides for every job, e.g. scale=tiny")
    args = ap.parse_args(argv)
    seeds = [int(s) for s in args.seeds.split(",") if s.strip()]
    t0 = time.monotonic()
    for i, seed in enumerate(seeds):
        t_seed = time.monotonic()
        print(f"[reproduce] seed {seed} ({i + 1}/{len(seeds)}): {len(FIRST)} job first, then {len(QUEUE)} on "
              f"{args.workers} worker{'s' * (args.workers > 1)}", flush=True)
        run_all([command(job, seed, args.overrides) for job in FIRST], workers=1, threads=None)
        run_all([command(job, seed, args.overrides) for job in QUEUE], workers=args.workers,
                threads=1 if args.workers > 1 else None)
        print(f"[reproduce] seed {seed} done in {clock(time.monotonic() - t_seed)} "
              f"(total {clock(time.monotonic() - t0)})", flush=True)
    if not args.no_report:
        seed_list = "[" + ",".join(map(str, seeds)) + "]"
        run_all([[*TBA, "stage=report", f"report.name={args.name}", f"report.seeds={seed_list}", *args.overrides]],
                workers=1, threads=None)
    print(f"[reproduce] done in {clock(time.monotonic() - t0)}", flush=True)


if __name__ == "__main__":
    main()
