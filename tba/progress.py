"""Progress of long loops: a tqdm bar on a terminal; in a log file (a pipe, `nohup`, a SLURM
output file, CI) plain lines instead, so a long job is seen to be alive.

Off a terminal a loop that has run `QUIET_S` seconds prints a line with what it does, how
far it is and the time left, then one at every further 10 % or every `EVERY_S` seconds,
whichever comes first, and one when it ends; a loop shorter than `QUIET_S` prints nothing.
"""

from __future__ import annotations

import sys
import time

from tqdm.auto import tqdm

QUIET_S = 10.0
EVERY_S = 30.0


def on_terminal() -> bool:
    return sys.stderr.isatty()


def clock(seconds: float) -> str:
    """6m30s, or 1h02m05s past an hour."""
    m, s = divmod(int(round(seconds)), 60)
    return f"{m // 60}h{m % 60:02d}m{s:02d}s" if m >= 60 else f"{m}m{s:02d}s"


class Lines:
    """tqdm's interface (update, n, set_postfix, close) as plain lines on stdout."""

    def __init__(self, total: int, desc: str, unit: str) -> None:
        self.total, self.desc, self.unit, self.n = max(int(total), 1), desc, unit, 0
        self.start = self.last_time = time.monotonic()
        self.last_tenth, self.postfix, self.printed = 0, "", False

    def line(self) -> str:
        spent = time.monotonic() - self.start
        left = spent * (self.total - self.n) / self.n if self.n else float("nan")
        eta = f", about {clock(left)} left" if self.n < self.total and self.n else ""
        extra = f" ({self.postfix})" if self.postfix else ""
        return (f"  [{self.desc}] {100 * self.n / self.total:3.0f} % ({self.n:,}/{self.total:,} {self.unit}s), "
                f"{clock(spent)}{eta}{extra}")

    def update(self, k: int = 1) -> None:
        self.n += k
        now = time.monotonic()
        if now - self.start < QUIET_S:
            return
        tenth = 10 * self.n // self.total
        if not self.printed or tenth > self.last_tenth or now - self.last_time >= EVERY_S:
            print(self.line(), flush=True)
            self.printed, self.last_tenth, self.last_time = True, tenth, now

    def set_postfix(self, **values) -> None:
        self.postfix = ", ".join(f"{k} {v}" for k, v in values.items())

    def close(self) -> None:
        if self.printed and self.last_tenth < 10:
            print(self.line(), flush=True)
        self.printed = False


def bar(total: int, desc: str, unit: str = "it"):
    """Progress over `total` steps: a tqdm bar on a terminal, plain lines in a log."""
    if on_terminal():
        return tqdm(total=total, desc=desc, unit=unit, leave=False, dynamic_ncols=True)
    return Lines(total, desc, unit)


def epochs(label: str, total: int):
    """A training's progress bar over `total` epochs: what the stage runner hands tba.model.fit
    (`fit.showing`) for every fit a stage runs."""
    return bar(total, label, unit="epoch")


def counter(label: str, unit: str = "sequence"):
    """A progress callback report(done, total), e.g. babble.simulate's, drawing a tqdm bar (silent off a terminal)."""
    state = {}

    def report(done: int, total: int) -> None:
        if "bar" not in state:
            state["bar"] = bar(total, label, unit=unit)
        state["bar"].update(done - state["bar"].n)
        if done >= total:
            state["bar"].close()

    return report
