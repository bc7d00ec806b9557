"""Output a person can follow in a log: progress lines off a terminal, stage lines as they
happen, and tables that fit 100 columns."""

from __future__ import annotations

import os
import subprocess
import sys
import time

from tba import progress


def test_off_a_terminal_a_long_loop_prints_a_line_every_tenth_and_a_short_one_nothing(monkeypatch, capsys):
    now = [0.0]
    monkeypatch.setattr(progress.time, "monotonic", lambda: now[0])
    short = progress.Lines(100, "short", "step")
    for _ in range(100):
        now[0] += 0.05  # 5 s in all: under progress.QUIET_S
        short.update()
    short.close()
    assert capsys.readouterr().out == ""
    long = progress.Lines(1000, "body", "epoch")
    for _ in range(1000):
        now[0] += 0.1  # 100 s in all
        long.update()
    long.close()
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].startswith("  [body]") and "left" in lines[0] and "epochs)" in lines[0]
    assert lines[-1].startswith("  [body] 100 % (1,000/1,000 epochs), 1m40s")
    assert 9 <= len(lines) <= 11  # one per tenth after the quiet start, none repeated


def test_off_a_terminal_a_slow_loop_prints_at_least_every_30_seconds(monkeypatch, capsys):
    now = [0.0]
    monkeypatch.setattr(progress.time, "monotonic", lambda: now[0])
    slow = progress.Lines(1000, "babble", "sequence")
    for _ in range(50):  # 5 % of the work in 250 s: no tenth is crossed
        now[0] += 5.0
        slow.update()
    assert len(capsys.readouterr().out.splitlines()) >= 250 // 30 - 1


def test_a_stage_writing_to_a_pipe_shows_its_lines_before_it_ends(tmp_path):
    env = {**os.environ, "MLFLOW_TRACKING_URI": f"sqlite:///{tmp_path / 'mlflow.db'}",
           "TBA_CACHE_DIR": str(tmp_path / "cache")}
    # 60 sequences a pose: tiny's 2 babble in about 1 s on a fast core, too close to the margins below
    proc = subprocess.Popen([sys.executable, "-m", "tba.cli", "stage=babble", "scale=tiny", "babble.workers=1",
                             "babble.sequences_per_pose=60", f"hydra.run.dir={tmp_path / 'out'}"], stdout=subprocess.PIPE, stderr=subprocess.DEVNULL,
                            stdin=subprocess.DEVNULL, text=True, env=env, cwd=tmp_path)
    arrived = [(time.monotonic(), line) for line in proc.stdout]
    end = time.monotonic()
    assert proc.wait() == 0
    first = next(t for t, line in arrived if line.startswith("babble: computing"))
    assert end - first > 1.0, arrived  # the stage's first line came while it still worked
    assert arrived[-1][0] - first > 1.0  # ... and its summary later, not all at the exit


def test_a_fit_shows_its_progress_only_through_the_bar_its_runner_installs(capsys):
    import torch

    from tba import pipeline
    from tba.model import fit
    from tba.model.mtrnn import MTRNN, Sizes

    sizes = Sizes(io=2, joints=1, fast=2, slow=1, pb=1, tau_io=1.0, tau_fast=1.0, tau_slow=5.0)
    model, teacher = MTRNN(sizes, torch.Generator().manual_seed(0)), torch.rand(3, 4, 2)
    cs0, pb = torch.zeros(3, 1, requires_grad=True), torch.zeros(3, 1)

    def train() -> None:
        fit.fit(model, teacher, cs0, pb, [cs0], 0.0, fit.Schedule(7, 0.01, report_every=5), label="recognition")

    train()  # the model layer alone: no bar, no line
    assert capsys.readouterr().out == ""
    shown = []

    class Bar:
        def update(self, k: int = 1) -> None:
            shown[-1][2] += k

        def set_postfix(self, **values) -> None:
            shown[-1][3].append(values["loss"])

        def close(self) -> None:
            shown[-1].append("closed")

    def bar(label: str, epochs: int) -> Bar:
        shown.append([label, epochs, 0, []])
        return Bar()

    with fit.showing(bar):
        train()
    assert shown == [["recognition", 7, 7, shown[0][3], "closed"]] and len(shown[0][3]) == 2  # epochs 5 and 7
    with pipeline.training_shown("body"):  # what the runner installs for a stage that trains
        assert fit._SHOWN.get() is progress.epochs
    assert fit._SHOWN.get() is None
