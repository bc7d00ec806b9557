"""`make reproduce`'s schedule: the job run first and the queue run every job of the sweep
files once, so running side by side neither drops nor repeats an experiment."""

from __future__ import annotations

import dataclasses
import itertools
import os
import signal
import subprocess
import sys
import time
from collections import Counter

import pytest
from omegaconf import OmegaConf

from tba import experiments, reproduce


def jobs(sweep: str, narrowing: tuple[str, ...] = ()) -> list[tuple[str, ...]]:
    """The multirun's jobs as sorted key=value tuples, the narrowing replacing the sweep
    file's value for its key as Hydra's BasicSweeper does."""
    params = dict(OmegaConf.load(reproduce.SWEEPS_DIR / f"{sweep}.yaml").hydra.sweeper.params)
    params.update(o.split("=", 1) for o in narrowing)
    axes = [[f"{k}={v}" for v in str(vals).split(",")] for k, vals in sorted(params.items())]
    return [tuple(job) for job in itertools.product(*axes)]


def test_the_first_job_and_the_queue_run_every_job_of_the_sweeps_exactly_once():
    scheduled = Counter(job for sweep, narrowing in reproduce.FIRST + reproduce.QUEUE
                        for job in jobs(sweep, narrowing))
    expected = Counter(job for sweep in reproduce.SWEEPS for job in jobs(sweep))
    assert scheduled == expected and set(scheduled.values()) == {1}


def test_the_reproduction_runs_every_paper_experiment_with_each_extractor_the_report_needs_and_no_other():
    from tests.conftest import compose_config

    default = compose_config().features.kind.value  # a job that names no extractor runs the default's
    settings = [dict(kv.split("=", 1) for kv in job) for sweep, narrowing in reproduce.FIRST + reproduce.QUEUE
                for job in jobs(sweep, narrowing)]
    scheduled = {(s["experiment"], s.get("features", default)) for s in settings}
    assert scheduled == {(e.name, f) for e in experiments.PAPER.values() for f in e.features}


def test_a_failing_job_stops_the_running_one_and_the_queue_and_names_the_command(tmp_path):
    started = tmp_path / "started"
    slow = [sys.executable, "-c", f"open({str(started)!r}, 'a').write('x'); import time; time.sleep(60)"]
    failing = [sys.executable, "-c", "raise SystemExit(3)"]
    t0 = time.monotonic()
    with pytest.raises(SystemExit, match="exit 3"):
        reproduce.run_all([slow, failing, slow, slow], workers=2)
    # the first may be stopped before it writes; the queued two never start
    assert time.monotonic() - t0 < 30 and (started.read_text() if started.exists() else "") in ("", "x")


def test_a_free_worker_takes_the_next_job_while_the_other_still_runs(tmp_path):
    log = tmp_path / "log"

    def job(name: str, seconds: float) -> list[str]:
        return [sys.executable, "-c", f"import time; time.sleep({seconds}); open({str(log)!r}, 'a').write({name!r})"]

    reproduce.run_all([job("long ", 3), job("a ", 0.2), job("b ", 0.2), job("c ", 0.2)], workers=2)
    assert log.read_text() == "a b c long "  # the short ones ran one after another beside the long one


def test_the_commands_narrow_the_sweep_file_and_pass_the_seed_and_overrides_last():
    cmd = reproduce.command(reproduce.QUEUE[0], 4, ["scale=tiny"])
    assert cmd[cmd.index("--config-name") + 1] == "dnn_vs_som"
    assert cmd[-2:] == ["seed=4", "scale=tiny"] and "experiment=fig17" in cmd and "-m" in cmd


def test_every_seeds_jobs_share_one_queue_each_reading_the_dnn_after_its_own_seeds_first_job():
    jobs = reproduce.schedule([0, 1, 2], ["scale=tiny"])
    n_first = len(reproduce.FIRST) * 3
    assert len(jobs) == (len(reproduce.FIRST) + len(reproduce.QUEUE)) * 3
    assert all(not j.after for j in jobs[:n_first])
    for j in jobs[n_first:]:
        # another extractor's job (SOM, spatial) reads the babbling only: it starts beside its seed's DNN job
        own = any(f"features={f}" in j.cmd for f in ("som", "spatial"))
        assert (not j.after) if own else {jobs[a].seed for a in j.after} == {j.seed}, j.cmd
        assert f"seed={j.seed}" in j.cmd
    assert sum("features=som" in j.cmd for j in jobs) == 2 * 3  # fig10_12's and fig17's SOM jobs
    # the queue runs job-major: the longest experiment of every seed before the next experiment
    assert [j.seed for j in jobs[n_first:n_first + 3]] == [0, 1, 2]
    assert len({tuple(j.cmd) for j in jobs}) == len(jobs)


def test_on_two_workers_a_seeds_longest_jobs_without_the_dnn_run_beside_its_dnn_job():
    jobs = reproduce.schedule([0], ["scale=tiny"])
    ready = [j for j in jobs if not j.after]  # what two free workers take at the start, in order
    assert "features=dnn" in ready[0].cmd and "experiment=fig10_12" in ready[0].cmd
    assert "features=spatial" in ready[1].cmd and "experiment=fig17_best" in ready[1].cmd
    assert "features=som" in ready[2].cmd and "experiment=fig17" in ready[2].cmd


def _writer(log, name: str, seconds: float) -> list[str]:
    """A job that sleeps, then appends its name to `log`."""
    return [sys.executable, "-c", f"import time; time.sleep({seconds}); open({str(log)!r}, 'a').write({name!r} + ' ')"]


def test_a_job_waits_for_the_jobs_it_reads_while_another_seeds_job_runs(tmp_path):
    log = tmp_path / "log"
    done = []
    jobs = [reproduce.Job(_writer(log, "first0:", 1.5), seed=0), reproduce.Job(_writer(log, "first1:", 0.2), seed=1)]
    jobs += [reproduce.Job(_writer(log, "later0:", 0.2), seed=0, after=[0]),
             reproduce.Job(_writer(log, "later1:", 0.2), seed=1, after=[1])]
    reproduce.run_all(jobs, workers=2, on_seed_done=lambda s, mine: done.append((s, len(mine))))
    # seed 1's later job ran while seed 0's first still did; seed 0's waited for its own first
    assert log.read_text().split() == ["first1:", "later1:", "first0:", "later0:"]
    assert jobs[2].start >= jobs[0].end and jobs[3].start < jobs[0].end
    assert done == [(1, 2), (0, 2)]
    seconds, seed = reproduce.critical_path(jobs)
    assert seed == 0 and seconds == pytest.approx((jobs[0].end - jobs[0].start) + (jobs[2].end - jobs[2].start))


def test_the_critical_path_is_the_longest_chain_of_a_job_and_the_jobs_it_waited_for():
    def job(start, end, after=()):
        return reproduce.Job(["x"], seed=0, after=list(after), start=start, end=end)

    # a job that waited for none (a SOM job) is a chain of its own, longer here than first + later
    jobs = [job(0, 5), job(5, 9, [0]), job(0, 12)]
    assert reproduce.critical_path(jobs) == (12, 0)
    jobs[1].end = 20
    assert reproduce.critical_path(jobs) == (20, 0)


def test_a_stage_computes_on_the_configs_threads_whatever_the_process_started_with(make_cfg, monkeypatch):
    # the thread count changes torch's and OpenBLAS's sums, so the runner sets both to
    # cfg.threads before a stage computes (the tiny pipeline's stored results hold at
    # OMP_NUM_THREADS=2 only so, measured); checked inside a real stage's compute
    import torch
    from threadpoolctl import threadpool_info, threadpool_limits

    from tba import pipeline
    from tba.stages import features

    class Seen(Exception):
        pass

    def compute(cfg, st, ins):
        raise Seen(torch.get_num_threads(), {p["num_threads"] for p in threadpool_info()},
                   os.environ["OPENBLAS_NUM_THREADS"])

    for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
        monkeypatch.setenv(var, "2")  # as the process started; restored after the test
    monkeypatch.setattr(features, "SPEC", dataclasses.replace(features.SPEC, compute=compute))
    before = torch.get_num_threads()
    torch.set_num_threads(2)
    try:
        with threadpool_limits(2), pytest.raises(Seen) as seen:
            pipeline.run("features", make_cfg("threads=1", "features=som"), quiet=True)
    finally:
        torch.set_num_threads(before)
    # torch's, the loaded BLAS libraries' and, for a library loaded later, the variable's
    assert seen.value.args == (1, {1}, "1")


def test_a_sigterm_stops_every_running_job_starts_no_other_and_ends_in_one_line_with_143(tmp_path):
    pids, later = tmp_path / "pids", tmp_path / "later"
    sleeper = f"import os, time; open({str(pids)!r}, 'a').write(f'{{os.getpid()}} '); time.sleep(60)"
    writer = f"open({str(later)!r}, 'w')"
    script = (f"import sys\nfrom tba import reproduce\n"
              f"jobs = [reproduce.Job([sys.executable, '-c', {sleeper!r}], seed=s) for s in (0, 1)]\n"
              f"jobs.append(reproduce.Job([sys.executable, '-c', {writer!r}], seed=0, after=[0]))\n"
              f"reproduce.run_all(jobs, workers=3)\n")
    proc = subprocess.Popen([sys.executable, "-c", script], stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 30
    while time.monotonic() < deadline and len(pids.read_text().split() if pids.exists() else []) < 2:
        time.sleep(0.1)
    proc.send_signal(signal.SIGTERM)
    out, err = proc.communicate(timeout=30)
    assert proc.returncode == 143, err
    assert err.strip().splitlines() == [err.strip()] and "stopped by SIGTERM: 2 running job(s)" in err
    assert "1 not started" in err and not later.exists()  # the job after the first never started
    for pid in map(int, pids.read_text().split()):
        with pytest.raises(ProcessLookupError):  # no job left running
            os.kill(pid, 0)


def test_through_slurm_every_job_names_the_slurm_launcher_and_the_report_drops_its_keys():
    launch = reproduce.launched("slurm", "tba-reproduce-1")
    jobs = reproduce.schedule([0], ["scale=tiny", "hydra.launcher.partition=cpu"], launch)
    assert all(j.cmd[-4:] == ["hydra/launcher=slurm", "hydra.launcher.name=tba-reproduce-1", "scale=tiny",
                              "hydra.launcher.partition=cpu"] for j in jobs)  # named, so a stop can scancel them
    assert reproduce.single_run(["scale=tiny", "hydra.launcher.partition=cpu", "+hydra.launcher.use_srun=false",
                                 "hydra/launcher=slurm"]) == ["scale=tiny"]
    assert reproduce.launched("local", "x") == () and all("hydra/launcher=slurm" not in j.cmd
                                                         for j in reproduce.schedule([0], ["scale=tiny"]))


def test_every_job_of_a_seed_writes_its_own_output_folder():
    subdirs = [next(a for a in j.cmd if a.startswith("hydra.sweep.subdir=")) for j in reproduce.schedule([0, 1], [])]
    assert len(set(subdirs)) == len(subdirs) and all(s.endswith("-${hydra.job.num}") for s in subdirs)
