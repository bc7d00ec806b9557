"""`make reproduce`: every paper experiment for each seed, then the report.

    python -m tba.reproduce                       # seeds 0,1,2 at paper scale, report 'paper'
    python -m tba.reproduce --seeds 0 scale=tiny  # any trailing overrides go to every job
    python -m tba.reproduce --workers 16          # default: the cores this process may use

One seed is one pass through the jobs of SWEEPS (the experiments of conf/experiment/): the
whole pipeline, babbling included, is replicated per seed, and within a seed every stage is
computed once and reused from the cache. Every seed's jobs share one queue of `--workers`
workers: a seed's FIRST job before its QUEUE's, each job taken by the first worker to be free,
each with the config's `threads` (one), so the numbers are the same on any number of workers. Progress is a line per job (the sweeps' own
`[sweep]` lines) and per seed; the critical path (the longest seed's first job and its longest
job after it) is printed at the end; the per-stage wall and CPU times land in MLflow, where
the report reads them.
"""

from __future__ import annotations

import argparse
import os
import signal
import subprocess
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

from tba.sweep import clock

SWEEPS_DIR = Path(__file__).resolve().parent.parent / "sweeps"
SWEEPS = ("dnn_vs_som", "paper_dnn")
TBA = [sys.executable, "-m", "tba.cli"]  # this interpreter's tba, whatever PATH holds
# A job is (sweep, overrides narrowing it); tests/test_reproduce.py checks that FIRST and QUEUE
# run every job of SWEEPS once. FIRST is the DNN extractor, which every later job of its seed
# reads. Every job computes on one thread (the config's `threads`): the DNN's matrix products
# gained from a second one when it ran alone, but a thread count the schedule hands out would
# change the numbers; the MTRNN work is bound by per-step overhead, where a second thread
# gained 7-20 % (measured, B = 150-600), so two jobs of one thread each nearly double it. A job is one
# experiment, taken by whichever worker is free, longest first, so that no fixed lane of several
# experiments idles beside another's remainder. A job that needs a stage another worker is
# computing waits on its cache lock: the PB experiments come after the DNN body they read,
# fig23 (fig17's DNN evaluation under its own name, a cache hit) last. Measured on seed 0
# (8b15b11, two fixed lanes): fig17's DNN chain and then fig18_22 were 47 of the 57 minutes,
# which no order of one seed's jobs shortens; the other lane ended 6 minutes earlier.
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


@dataclass
class Job:
    cmd: list[str]
    seed: int | None = None
    after: list[int] = field(default_factory=list)  # the jobs (indices) that must end first
    start: float | None = None
    end: float | None = None


def schedule(seeds: list[int], overrides: list[str]) -> list[Job]:
    """Every seed's FIRST jobs, then the QUEUE's jobs seed by seed in QUEUE's order (longest
    first), each after its own seed's FIRST (they read the DNN features it computes)."""
    jobs = [Job(command(job, s, overrides), s) for job in FIRST for s in seeds]
    first = {s: [i for i, j in enumerate(jobs) if j.seed == s] for s in seeds}
    return jobs + [Job(command(job, s, overrides), s, first[s]) for job in QUEUE for s in seeds]


def cores() -> int:
    """The cores this process may run on (a cgroup or taskset narrows them), not the machine's."""
    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count() or 1


def run_all(jobs: list[Job] | list[list[str]], workers: int, on_seed_done=None) -> list[Job]:
    """The jobs, `workers` at a time, each started as a worker frees and its `after` have ended,
    each with the config's `threads` (1: a thread count given by the schedule would change the
    numbers, tba/config.py); the first failure stops the rest. `on_seed_done(seed, jobs)` is called as a seed's last job ends. A SIGTERM
    to the reproduction goes to every running sweep, which closes its runs KILLED."""
    jobs = [j if isinstance(j, Job) else Job(j) for j in jobs]
    todo, running = list(range(len(jobs))), {}

    def ready() -> list[int]:
        return [i for i in todo if all(jobs[a].end is not None for a in jobs[i].after)]

    previous = signal.signal(signal.SIGTERM, lambda signum, frame: [c.send_signal(signum) for c in running.values()])
    try:
        while todo or running:
            while len(running) < workers and (can := ready()):
                i = can[0]
                todo.remove(i)
                jobs[i].start = time.monotonic()
                running[i] = subprocess.Popen(jobs[i].cmd, stdin=subprocess.DEVNULL)
            for i, child in list(running.items()):
                code = child.poll()
                if code is None:
                    continue
                del running[i]
                jobs[i].end = time.monotonic()
                if code != 0:
                    for other in running.values():
                        other.send_signal(signal.SIGTERM)
                    for other in running.values():
                        other.wait()
                    raise SystemExit(f"[reproduce] failed (exit {code}): {' '.join(child.args[2:])}")
                s = jobs[i].seed
                if on_seed_done and s is not None and all(j.end is not None for j in jobs if j.seed == s):
                    on_seed_done(s, [j for j in jobs if j.seed == s])
            time.sleep(0.5)
    finally:
        signal.signal(signal.SIGTERM, previous)
    return jobs


def critical_path(jobs: list[Job]) -> tuple[float, int]:
    """(seconds, seed) of the longest chain a seed's jobs allow: its first jobs one after
    another, then its longest job after them; no number of workers makes a seed shorter."""
    chains = {}
    for s in {j.seed for j in jobs}:
        mine = [j for j in jobs if j.seed == s]
        first = sum(j.end - j.start for j in mine if not j.after)
        chains[s] = first + max((j.end - j.start for j in mine if j.after), default=0.0)
    seed = max(chains, key=chains.get)
    return chains[seed], seed


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seeds", default="0,1,2", help="comma-separated seeds (independent replicates)")
    ap.add_argument("--name", default="paper", help="the report: reports/NAME/")
    ap.add_argument("--no-report", action="store_true", help="run the experiments only")
    ap.add_argument("--workers", type=int, default=cores(),
                    help="jobs at a time, every seed's in one queue (default: the cores this process may use)")
    ap.add_argument("overrides", nargs="*", help="Hydra overrides for every job, e.g. scale=tiny")
    args = ap.parse_args(argv)
    if args.workers < 1:
        ap.error(f"--workers must be at least 1, got {args.workers}")
    seeds = [int(s) for s in args.seeds.split(",") if s.strip()]
    t0 = time.monotonic()
    jobs = schedule(seeds, args.overrides)
    print(f"[reproduce] seeds {','.join(map(str, seeds))}: {len(jobs)} jobs ({len(FIRST)} first and {len(QUEUE)} "
          f"after it a seed) on {args.workers} worker{'s' * (args.workers > 1)}, {cores()} cores", flush=True)

    def seed_done(seed: int, mine: list[Job]) -> None:
        span = max(j.end for j in mine) - min(j.start for j in mine)
        print(f"[reproduce] seed {seed} done in {clock(span)} (total {clock(time.monotonic() - t0)})", flush=True)

    run_all(jobs, args.workers, on_seed_done=seed_done)
    path, seed = critical_path(jobs)
    print(f"[reproduce] experiments done in {clock(time.monotonic() - t0)} on {args.workers} "
          f"worker{'s' * (args.workers > 1)}; critical path {clock(path)} (seed {seed}: its first job, then its "
          f"longest)", flush=True)
    if not args.no_report:
        seed_list = "[" + ",".join(map(str, seeds)) + "]"
        run_all([[*TBA, "stage=report", f"report.name={args.name}", f"report.seeds={seed_list}", *args.overrides]],
                workers=1)
    print(f"[reproduce] done in {clock(time.monotonic() - t0)}", flush=True)


if __name__ == "__main__":
    main()
