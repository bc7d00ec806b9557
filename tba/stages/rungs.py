"""Stage `rungs`: the forward-model ladder's rungs that read no image (docs/method.md, "The
forward-model ladder"): the object stays, the nearest training motions, the reference
network and the MTRNN on the recorded position, per tool of ladder.tools.

Each rung learns from the tool's training sequences of the one split (its babbling with the
training seed) and predicts the final object position of every held-out motion (the tool's
babbling with eval.goal_seed). What it stores are predictions, in pixels; the ladder stage
scores them beside the body's, so every body of the same babbling shares this stage's work.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from tba import artifacts, progress
from tba.config import select
from tba.evaluation.rungs import IMAGE_FREE_RUNGS
from tba.schema import keyed
from tba.sim.dataset import partition
from tba.stages import data as datasets
from tba.stages.entry import Entry
from tba.stages.stage import Stage

STAGE = "rungs"
VERSION = 1
MAIN = "rungs.npz"
# the MLflow metrics of its run, by tool only in the run's metrics.csv (tracking.headline)
HEADLINE = ("rungs.*",)


@dataclass
class Rungs:
    predicted: dict  # tool -> rung -> (H, 2) predicted final object px of the held-out motions
    train: dict  # tool -> the training babbling indices the rungs learnt from
    path: Path


def inputs(cfg) -> dict:
    return {**{f"train:{t}": ("babble", datasets.tool_cfg(cfg, t, "ladder.tools")) for t in cfg.ladder.tools},
            **{f"held:{t}": ("babble", datasets.heldout_cfg(cfg, t)) for t in cfg.ladder.tools}}


def payload(cfg) -> dict:
    # the position rung is an MTRNN trained by the body's code on the body's settings
    return select(cfg, keyed(STAGE) + keyed("body"))


def compute(cfg, st: Entry, ins) -> None:
    arrays, meta = {}, {"cache_key": st.key, "tools": list(cfg.ladder.tools), "rungs": list(IMAGE_FREE_RUNGS)}
    bar = progress.bar(len(cfg.ladder.tools) * len(IMAGE_FREE_RUNGS), "rungs", unit="rung")
    seconds = dict.fromkeys(IMAGE_FREE_RUNGS, 0.0)
    for t in cfg.ladder.tools:
        train, held = ins[f"train:{t}"].arrays, ins[f"held:{t}"].arrays
        seqs, _ = partition(train, cfg.split)  # never a held-out sequence of the one split
        arrays[f"train.{t}"] = seqs
        for name, rung in IMAGE_FREE_RUNGS.items():
            start = time.perf_counter()
            arrays[f"{name}.{t}"] = rung(train, seqs, held, cfg).astype(np.float32)
            seconds[name] += time.perf_counter() - start
            bar.update()
    bar.close()
    st.save_metrics({f"rungs.seconds.{name}": s for name, s in seconds.items()})
    artifacts.save_arrays(st.main, arrays, meta)


def load(cfg, st: Entry, ins) -> Rungs:
    arrays, meta = artifacts.load_arrays(st.main, what="ladder rungs")
    return Rungs({t: {r: arrays[f"{r}.{t}"] for r in meta["rungs"]} for t in meta["tools"]},
                 {t: arrays[f"train.{t}"] for t in meta["tools"]}, st.main)


def summary(cfg, r: Rungs, st: Entry) -> tuple[str, dict]:
    return (f"rungs: {', '.join(IMAGE_FREE_RUNGS)} on the held-out motions of {', '.join(r.predicted)}",
            {"predictions": st.main})


SPEC = Stage(STAGE, VERSION, MAIN, inputs=inputs, compute=compute, load=load,
             summary=summary, headline=HEADLINE, payload=payload)
