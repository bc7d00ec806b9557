"""`make reproduce`: every paper experiment for each seed, then the report.

    python -m tba.reproduce                       # seeds 0,1,2 at paper scale, report 'paper'
    python -m tba.reproduce --seeds 0 scale=tiny  # any trailing overrides go to every job
    python -m tba.reproduce --workers 16          # default: the cores this process may use
    python -m tba.reproduce --launcher slurm hydra.launcher.partition=cpu   # docs/cluster.md

One seed is one pass through the jobs of SWEEPS (the experiments of conf/experiment/): the
whole pipeline, babbling included, is replicated per seed, and within a seed every stage is
computed once and reused from the cache. Every seed's jobs share one queue of `--workers`
workers: a seed's FIRST job before the QUEUE's jobs that read it, each job taken by the first
worker to be free, each with the config's `threads` (one), so the numbers are the same on any
number of workers. Progress is a line per job (the sweeps' own `[sweep]` lines) and per seed;
the critical path (the longest chain of a job and the job it waits for) is printed at the end;
the per-stage wall and CPU times land in MLflow, where the report reads them. With
`--launcher slurm` every job is a sweep submitted through conf/hydra/launcher/slurm.yaml, each
submitted as soon as the jobs it reads have ended; SLURM decides what runs, and the report is
built here from the tracking server's store.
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
SWEEPS = ("dnn_vs_som", "best", "paper_dnn")
TBA = [sys.executable, "-m", "tba.cli"]  # this interpreter's tba, whatever PATH holds
# A job is (sweep, overrides narrowing it); tests/test_reproduce.py checks that FIRST and QUEUE
# run every job of SWEEPS once. FIRST is the DNN extractor, which every later job of its seed
# that uses it reads (`reads_first`); a SOM job reads only the babbling, so it starts beside
# FIRST and waits for the babbling under its cache lock. Every job computes on one thread (the
# config's `threads`): the DNN's matrix products gained from a second one when it ran alone,
# but a thread count the schedule hands out would change the numbers; the MTRNN work is bound
# by per-step overhead, where a second thread gained 7-20 % (measured, B = 150-600), so two jobs
# of one thread each nearly double it. A job is one experiment, taken by whichever worker is
# free, first ready in QUEUE's order (longest first), so that no fixed lane of several
# experiments idles beside another's remainder. A job that needs a stage another worker is
# computing waits on its cache lock: the PB experiments come after the DNN body they read,
# fig23 (fig17's DNN evaluation under its own name, a cache hit) last. Measured on seed 0
# (2 workers): with every job after FIRST, FIRST ran alone for 5m45s and the seed took 31m00s
# (critical path 25m10s); with the SOM jobs beside it 30m55s (critical path 23m04s): the two
# cores are busy either way, so a seed's wall is its CPU over two (docs/benchmarks.md).
FIRST = (("dnn_vs_som", ("experiment=fig10_12", "features=dnn")),)
QUEUE = (
    ("dnn_vs_som", ("experiment=fig17", "features=dnn")),
    # the best recipe's Fig. 17 (its own extractor: it starts beside FIRST)
    ("best", ("experiment=fig17_best", "features=spatial")),
    ("dnn_vs_som", ("experiment=fig17", "features=som")),
    ("dnn_vs_som", ("experiment=fig10_12", "features=som")),
    ("paper_dnn", ("experiment=fig18_22",)),
    ("paper_dnn", ("experiment=fig14",)),
    ("paper_dnn", ("experiment=fig13",)),
    ("paper_dnn", ("experiment=fig15_16",)),
    ("paper_dnn", ("experiment=fig23",)),
)


# what each job's sweep adds to run through a launcher (conf/hydra/launcher/); the user's
# trailing overrides come after, so `hydra.launcher.partition=cpu` sets the launcher's key
LAUNCHERS = {"local": (), "slurm": ("hydra/launcher=slurm",)}


def command(job: tuple[str, tuple[str, ...]], seed: int, overrides: list[str], launcher: tuple[str, ...] = ()) -> list[str]:
    """The job's sweep, its jobs' output folders named for it: every job's sweep has job 0, and
    two at once in one hydra.sweep.dir would write one folder."""
    sweep, narrowing = job
    name = "-".join([f"seed{seed}", *(o.split("=", 1)[1] for o in narrowing)])
    return [*TBA, "-m", "--config-dir", str(SWEEPS_DIR), "--config-name", sweep, *narrowing,
            f"hydra.sweep.subdir={name}-${{hydra.job.num}}", f"seed={seed}", *launcher, *overrides]


def launched(launcher: str, name: str) -> tuple[str, ...]:
    """The overrides that send a job's sweep through `launcher`, its cluster jobs named `name`."""
    return LAUNCHERS[launcher] + ((f"hydra.launcher.name={name}",) if LAUNCHERS[launcher] else ())


def cancel(name: str) -> None:
    """SLURM's jobs of this reproduction: a sweep stopped while it waits for them leaves them
    queued or running otherwise."""
    out = subprocess.run(["scancel", "--name", name], capture_output=True, text=True)
    if out.returncode != 0:
        print(f"[reproduce] scancel --name {name} failed: {out.stderr.strip()}; cancel its jobs by hand",
              file=sys.stderr, flush=True)


def single_run(overrides: list[str]) -> list[str]:
    """The overrides that also apply to a single run (the report): not the launcher's."""
    return [o for o in overrides if not o.lstrip("+~").startswith(("hydra.launcher", "hydra/launcher"))]


@dataclass
class Job:
    cmd: list[str]
    seed: int | None = None
    after: list[int] = field(default_factory=list)  # the jobs (indices) that must end first
    start: float | None = None
    end: float | None = None


def reads_first(job: tuple[str, tuple[str, ...]]) -> bool:
    """Whether `job` reads its seed's FIRST extractor: every job but one naming another."""
    first = {o for _, narrowing in FIRST for o in narrowing if o.startswith("features=")}
    own = {o for o in job[1] if o.startswith("features=")}
    return not own or bool(own & first)


def schedule(seeds: list[int], overrides: list[str], launcher: tuple[str, ...] = ()) -> list[Job]:
    """Every seed's FIRST jobs, then the QUEUE's jobs seed by seed in QUEUE's order (longest
    first), each that reads FIRST's extractor after its own seed's FIRST."""
    jobs = [Job(command(job, s, overrides, launcher), s) for job in FIRST for s in seeds]
    first = {s: [i for i, j in enumerate(jobs) if j.seed == s] for s in seeds}
    return jobs + [Job(command(job, s, overrides, launcher), s, first[s] if reads_first(job) else [])
                   for job in QUEUE for s in seeds]


def cores() -> int:
    """The cores this process may run on (a cgroup or taskset narrows them), not the machine's."""
    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count() or 1


def run_all(jobs: list[Job] | list[list[str]], workers: int, on_seed_done=None, on_stop=None) -> list[Job]:
    """The jobs, `workers` at a time, each started as a worker frees and its `after` have ended,
    each with the config's `threads` (1: a thread count given by the schedule would change the
    numbers, tba/config.py); the first failure stops the rest. `on_seed_done(seed, jobs)` is
    called as a seed's last job ends. A SIGTERM to the reproduction goes to every running sweep,
    which closes its runs KILLED; no further job starts, and it ends with one line and exit 143.
    `on_stop()` is called once the running jobs have ended, after a failure or a SIGTERM (to
    cancel what they submitted elsewhere)."""
    jobs = [j if isinstance(j, Job) else Job(j) for j in jobs]
    todo, running, stopped, told = list(range(len(jobs))), {}, [], set()

    def tell(child: subprocess.Popen) -> None:
        if child.pid not in told:  # once: a second SIGTERM must not interrupt a sweep closing its runs
            told.add(child.pid)
            child.send_signal(signal.SIGTERM)

    def stop(signum, frame) -> None:
        stopped.append(signum)
        for child in list(running.values()):
            tell(child)

    def end_all() -> None:
        for child in running.values():
            try:
                child.wait(timeout=120)
            except subprocess.TimeoutExpired:  # a sweep that cannot close its runs is not waited for forever
                child.kill()
                child.wait()
        if on_stop:
            on_stop()

    def ready() -> list[int]:
        return [i for i in todo if all(jobs[a].end is not None for a in jobs[i].after)]

    previous = signal.signal(signal.SIGTERM, stop)
    try:
        while todo or running:
            while not stopped and len(running) < workers and (can := ready()):
                i = can[0]
                jobs[i].start = time.monotonic()
                running[i] = subprocess.Popen(jobs[i].cmd, stdin=subprocess.DEVNULL)
                todo.remove(i)
                if stopped:  # the signal came as it started
                    tell(running[i])
            if stopped:
                n = len(running)
                end_all()
                print(f"[reproduce] stopped by SIGTERM: {n} running job(s) stopped, their runs closed KILLED; "
                      f"{len(todo)} not started (run it again to finish: finished stages are cache hits)",
                      file=sys.stderr, flush=True)
                raise SystemExit(128 + signal.SIGTERM)
            for i, child in list(running.items()):
                code = child.poll()
                if code is None or stopped:  # a job SIGTERM stopped is neither a failure nor a seed done
                    continue
                del running[i]
                jobs[i].end = time.monotonic()
                if code != 0:
                    for other in list(running.values()):
                        tell(other)
                    end_all()
                    raise SystemExit(f"[reproduce] failed (exit {code}): {' '.join(child.args[2:])}")
                s = jobs[i].seed
                if on_seed_done and s is not None and all(j.end is not None for j in jobs if j.seed == s):
                    on_seed_done(s, [j for j in jobs if j.seed == s])
            time.sleep(0.5)
    finally:
        signal.signal(signal.SIGTERM, previous)
    return jobs


def critical_path(jobs: list[Job]) -> tuple[float, int]:
    """(seconds, seed) of the longest chain of jobs, each after the one it waited for: no
    number of workers makes a reproduction shorter."""
    def chain(i: int) -> float:
        return jobs[i].end - jobs[i].start + max((chain(a) for a in jobs[i].after), default=0.0)

    longest = max(range(len(jobs)), key=chain)
    return chain(longest), jobs[longest].seed


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seeds", default="0,1,2", help="comma-separated seeds (independent replicates)")
    ap.add_argument("--name", default="paper", help="the report: reports/NAME/")
    ap.add_argument("--no-report", action="store_true", help="run the experiments only")
    ap.add_argument("--workers", type=int, default=None,
                    help="jobs at a time, every seed's in one queue (default: the cores this process may use; "
                         "with --launcher slurm, every job whose upstream has ended)")
    ap.add_argument("--launcher", choices=sorted(LAUNCHERS), default="local",
                    help="where the jobs run: here, or each job's sweep submitted to SLURM (docs/cluster.md)")
    ap.add_argument("overrides", nargs="*", help="Hydra overrides for every job, e.g. scale=tiny")
    args = ap.parse_args(argv)
    if args.workers is not None and args.workers < 1:
        ap.error(f"--workers must be at least 1, got {args.workers}")
    seeds = [int(s) for s in args.seeds.split(",") if s.strip()]
    t0 = time.monotonic()
    name = f"tba-reproduce-{os.getpid()}"
    jobs = schedule(seeds, args.overrides, launched(args.launcher, name))
    if args.workers is None:  # SLURM's queue, not this process, decides how many run at once
        args.workers = len(jobs) if args.launcher == "slurm" else cores()
    if args.launcher == "slurm":
        print(f"[reproduce] through SLURM: every job logs to {os.environ.get('MLFLOW_TRACKING_URI', 'sqlite:///mlflow.db')}"
              f" and caches in {os.environ.get('TBA_CACHE_DIR', 'cache')}: both must be reachable from "
              f"every node (docs/cluster.md)", flush=True)
    print(f"[reproduce] seeds {','.join(map(str, seeds))}: {len(jobs)} jobs ({len(FIRST)} first and {len(QUEUE)} "
          f"more a seed, those that read the first after it) on {args.workers} worker{'s' * (args.workers > 1)}, {cores()} cores", flush=True)

    def seed_done(seed: int, mine: list[Job]) -> None:
        span = max(j.end for j in mine) - min(j.start for j in mine)
        print(f"[reproduce] seed {seed} done in {clock(span)} (total {clock(time.monotonic() - t0)})", flush=True)

    run_all(jobs, args.workers, on_seed_done=seed_done,
            on_stop=(lambda: cancel(name)) if args.launcher == "slurm" else None)
    path, seed = critical_path(jobs)
    print(f"[reproduce] experiments done in {clock(time.monotonic() - t0)} on {args.workers} "
          f"worker{'s' * (args.workers > 1)}; critical path {clock(path)} (seed {seed}: its longest job after the "
          f"job it waits for)", flush=True)
    if not args.no_report:
        seed_list = "[" + ",".join(map(str, seeds)) + "]"
        run_all([[*TBA, "stage=report", f"report.name={args.name}", f"report.seeds={seed_list}",
                   *single_run(args.overrides)]], workers=1)
    print(f"[reproduce] done in {clock(time.monotonic() - t0)}", flush=True)


if __name__ == "__main__":
    main()
