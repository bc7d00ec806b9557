"""Stage `babble`: body babbling with one tool -> a cached data set (docs/method.md, "Babbling").

Simulates the data set of cfg.tool (or the runner finds it in the cache, tba/pipeline.py)
and logs one MLflow run: the flattened config, the metrics of the data set, a PNG contact
sheet and a Rerun recording. Later stages read it for each tool they need.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Optional

import numpy as np
from omegaconf import OmegaConf

from tba import artifacts, progress, tracking
from tba.config import select
from tba.schema import keyed
from tba.sim import babble as sim_babble
from tba.sim import dataset, show, visibility
from tba.sim import pool as sim_pool
from tba.stages.entry import Entry
from tba.stages.stage import Stage

STAGE = "babble"
VERSION = dataset.VERSION
MAIN = "dataset.npz"
# the MLflow metrics of its run, by tool only in the run's metrics.csv (tracking.headline)
HEADLINE = ("babble.*",)
# what determines the data: the seed, the scene, the tool and the protocol; never worker
# counts, chunk sizes or the selection later stages apply
KEY = keyed(STAGE)  # the settings declared key="babble" in tba/config.py


@dataclass
class BabbleResult:
    path: Path  # the data set file
    arrays: dict[str, np.ndarray]
    meta: dict
    cache_key: str
    cache_hit: bool
    run_id: Optional[str]  # None when loaded from the cache without a run


def inputs(cfg) -> dict:
    return {}


def compute(cfg, st: Entry, ins) -> None:
    # a stage babbling several tools shares one pool among them (sim_pool.sharing)
    data = sim_babble.simulate(cfg, pool=sim_pool.shared_pool(),
                               progress=progress.counter(f"babble {cfg.tool.name}"))
    seconds = float(data.pop("seconds"))
    n, t = data["joints"].shape[:2]
    moving = [j for j in cfg.scene.arm.joints if j.moving]
    data["joint_range"] = np.array([list(j.range) for j in moving], np.float32)
    meta = {
        "tool": cfg.tool.name,
        "joint_names": [j.name for j in moving],
        "sample_period_s": cfg.babble.sample_period_s,
        "cache_key": st.key,
        # what determines the data, not where it was written or how fast: the same
        # config and seed give the same bytes
        "config": select(cfg, KEY),
    }
    tool = cfg.tool.name
    show.contact_sheet(st.output("figures", f"contact_sheet_{tool}.png"), data, cfg.tracking.contact_sheet_sequences,
                       cfg.babble.sample_period_s, f"babbling with tool {tool}: camera frames")
    show.record(st.output("recordings", f"babble_{tool}.rrd"), cfg, data, meta, st.run.run_id)
    artifacts.write_text(st.output("dataset", "config.yaml"), OmegaConf.to_yaml(cfg, resolve=True))
    # how fast it was made stays out of the data set, so the same config gives the same bytes
    st.save_metrics({**dataset.summarize(data), **visibility.view(cfg), "babble.seconds": seconds,
                     "babble.frames_per_s": n * t / seconds,
                     "babble.workers": float(sim_pool.worker_count(cfg.babble))})
    dataset.save(st.main, data, meta)  # last: the entry is complete once dataset.npz exists


def load(cfg, st: Entry, ins) -> BabbleResult:
    arrays, meta = dataset.load(st.main)
    return BabbleResult(st.main, arrays, meta, st.key, st.hit, st.run_id)


def tool(cfg) -> str:
    return cfg.tool.name


def log(cfg, st: Entry, r: BabbleResult) -> None:
    tracking.set_tag(st.run, "tba.dataset", str(st.main))


def summary(cfg, r: BabbleResult, st: Entry) -> tuple[str, dict]:
    m, tool = st.metrics, cfg.tool.name
    rrd = st.outputs / "recordings" / f"babble_{tool}.rrd"
    return (f"babble {tool}: {int(m['babble.sequences'])} sequences, {int(m['babble.frames'])} frames made at "
            f"{m['babble.frames_per_s']:.0f} frames/s; contact {100 * m['babble.contact_fraction']:.0f} %, "
            f"moved >= 1 px {100 * m['babble.moved_fraction']:.0f} %",
            {"data set": st.main, "recording": f"{rrd}  (view: rerun {rrd})",
             "figure": st.outputs / "figures" / f"contact_sheet_{tool}.png"})


SPEC = Stage(STAGE, VERSION, MAIN, inputs=inputs, compute=compute, load=load, summary=summary,
             headline=HEADLINE, log=log, tool=tool)
