"""`make reproduce`: every paper experiment for each seed, then the report.

    python -m tba.reproduce                       # seeds 0,1,2 at paper scale, report 'paper'
    python -m tba.reproduce --seeds 0 scale=tiny  # any trailing overrides go to every job

One seed is one pass through the sweeps of SWEEPS (the experiments of conf/experiment/):
the whole pipeline, babbling included, is replicated per seed, and within a seed every
stage is computed once and reused from the cache. Progress is a line per job (the
sweeps' own `[sweep]` lines) and per seed; the per-stage times land in MLflow, where the
report reads them.
"""

from __future__ import annotations

import argparse
import signal
import subprocess
import sys
import time
from pathlib import Path

from tba.sweep import clock

SWEEPS_DIR = Path(__file__).resolve().parent.parent / "sweeps"
# dnn_vs_som first: it computes every upstream stage that paper_dnn then reuses
SWEEPS = ("dnn_vs_som", "paper_dnn")


def tba(*args: str) -> None:
    cmd = [sys.executable, "-m", "tba.cli", *args]
    child = subprocess.Popen(cmd, stdin=subprocess.DEVNULL)
    # a SIGTERM to the reproduction goes to its sweep, which closes its runs KILLED and stops;
    # without this the sweep would go on alone after its parent died
    previous = signal.signal(signal.SIGTERM, lambda signum, frame: child.send_signal(signum))
    try:
        code = child.wait()
    finally:
        signal.signal(signal.SIGTERM, previous)
    if code != 0:
        raise SystemExit(f"[reproduce] failed (exit {code}): {' '.join(cmd[2:])}")


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seeds", default="0,1,2", help="comma-separated seeds (independent replicates)")
    ap.add_argument("--name", default="paper", help="the report: reports/NAME/")
    ap.add_argument("--no-report", action="store_true", help="run the experiments only")
    ap.add_argument("overrides", nargs="*", help="Hydra overrides for every job, e.g. scale=tiny")
    args = ap.parse_args(argv)
    seeds = [int(s) for s in args.seeds.split(",") if s.strip()]
    t0 = time.monotonic()
    for i, seed in enumerate(seeds):
        t_seed = time.monotonic()
        for sweep in SWEEPS:
            print(f"[reproduce] seed {seed} ({i + 1}/{len(seeds)}): sweep {sweep}", flush=True)
            tba("-m", "--config-dir", str(SWEEPS_DIR), "--config-name", sweep, f"seed={seed}", *args.overrides)
        print(f"[reproduce] seed {seed} done in {clock(time.monotonic() - t_seed)} "
              f"(total {clock(time.monotonic() - t0)})", flush=True)
    if not args.no_report:
        seed_list = "[" + ",".join(map(str, seeds)) + "]"
        tba("stage=report", f"report.name={args.name}", f"report.seeds={seed_list}", *args.overrides)
    print(f"[reproduce] done in {clock(time.monotonic() - t0)}", flush=True)


if __name__ == "__main__":
    main()
