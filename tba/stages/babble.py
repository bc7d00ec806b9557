"""Stage `babble`: body babbling with one tool -> a cached data set (docs/method.md, "Babbling").

`run(cfg)` simulates, or finds in the cache, the data set of cfg.tool and logs one MLflow
run: the flattened config, the metrics of the data set, a PNG contact sheet and a Rerun
recording. Later stages call it for each tool they need.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Optional

import numpy as np
from omegaconf import OmegaConf

from tba import artifacts, cache, progress, tracking
from tba.config import keyed, select
from tba.sim import babble as sim_babble
from tba.sim import dataset, show, visibility
from tba.sim import pool as sim_pool
from tba.stages import graph, runner
from tba.validate import validate

STAGE = "babble"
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


def cache_payload(cfg) -> dict:
    return select(cfg, KEY)


def cache_key(cfg) -> str:
    return graph.memo(STAGE, cfg, lambda: cache.key(STAGE, dataset.VERSION, cache_payload(cfg), code=[__name__]))


def summarize(arrays: dict[str, np.ndarray]) -> dict[str, float]:
    """The data set's metrics, named as MLflow logs them (a function of the data alone)."""
    n, t = arrays["joints"].shape[:2]
    touched = arrays["contact"].any(axis=1)  # (N,)
    shift = dataset.displacement_px(arrays)  # (N,) final displacement in pixels
    moved = shift >= 1.0
    parts = np.bitwise_or.reduce(arrays["contact_parts"], axis=1)  # (N,) what touched it in the sequence
    m = {
        "babble.sequences": n,
        "babble.frames": n * t,
        "babble.contact_fraction": touched.mean(),
        "babble.hand_contact_fraction": (parts & 1 > 0).mean(),
        "babble.distinctive_contact_fraction": (parts & dataset.DISTINCTIVE > 0).mean(),
        "babble.moved_fraction": moved.mean(),
        "babble.median_displacement_px": float(np.median(shift)),
        "babble.off_desk_fraction": (arrays["object_pos"][:, -1, 2] < 0).mean(),
        "babble.max_tracking_error_rad": float(np.abs(arrays["joints"] - arrays["targets"]).max()),
    }
    for p in np.unique(arrays["pose_index"]):
        sel = arrays["pose_index"] == p
        m[f"babble.contact_fraction.pose{p}"] = touched[sel].mean()
        m[f"babble.moved_fraction.pose{p}"] = moved[sel].mean()
    return {k: float(v) for k, v in m.items()}


def progress_bar(label: str):
    """A babble.simulate progress callback drawing a tqdm bar (silent off a terminal)."""
    state = {}

    def report(done: int, total: int) -> None:
        if "bar" not in state:
            state["bar"] = progress.bar(total, label, unit="sequence")
        state["bar"].update(done - state["bar"].n)
        if done >= total:
            state["bar"].close()

    return report


def _simulate(cfg, st: runner.Stage, pool) -> tuple[dict, dict]:
    data = sim_babble.simulate(cfg, pool=pool, progress=progress_bar(f"babble {cfg.tool.name}"))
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
        "config": cache_payload(cfg),
    }
    tool = cfg.tool.name
    show.contact_sheet(st.output("figures", f"contact_sheet_{tool}.png"), data, cfg.tracking.contact_sheet_sequences,
                       cfg.babble.sample_period_s, f"babbling with tool {tool}: camera frames")
    show.record(st.output("recordings", f"babble_{tool}.rrd"), cfg, data, meta, st.run.run_id)
    artifacts.write_text(st.output("dataset", "config.yaml"), OmegaConf.to_yaml(cfg, resolve=True))
    # how fast it was made stays out of the data set, so the same config gives the same bytes
    st.save_metrics({**summarize(data), **visibility.view(cfg), "babble.seconds": seconds, "babble.frames_per_s": n * t / seconds,
                     "babble.workers": float(sim_pool.worker_count(cfg.babble))})
    dataset.save(st.main, data, meta)  # last: the entry is complete once dataset.npz exists
    return data, meta


def load(cfg) -> Optional[BabbleResult]:
    """The cached data set of cfg.tool, without a run; None if it was never made."""
    key = cache_key(cfg)
    path = cache.entry(cfg.paths.cache, STAGE, key) / "dataset.npz"
    if not path.exists():
        return None
    arrays, meta = dataset.load(path)
    return BabbleResult(path, arrays, meta, key, True, None)


@graph.invocation
def run(cfg, pool=None, quiet: bool = False, parent: Optional[str] = None) -> BabbleResult:
    validate(cfg)
    key = cache_key(cfg)
    tool = cfg.tool.name
    with runner.begin(cfg, STAGE, key, "dataset.npz", tool=tool, run_name=f"babble-{tool}", parent=parent) as st:
        if st.hit:
            arrays, meta = dataset.load(st.main)
        else:
            arrays, meta = _simulate(cfg, st, pool)
        tracking.set_tag(st.run, "tba.dataset", str(st.main))
        st.publish()
    if not quiet:
        m = st.metrics
        rrd = st.outputs / "recordings" / f"babble_{tool}.rrd"
        print(runner.summary(st, f"babble {tool}: {int(m['babble.sequences'])} sequences, {int(m['babble.frames'])} "
                                 f"frames made at {m['babble.frames_per_s']:.0f} frames/s; contact "
                                 f"{100 * m['babble.contact_fraction']:.0f} %, moved >= 1 px "
                                 f"{100 * m['babble.moved_fraction']:.0f} %",
                             {"data set": st.main, "recording": f"{rrd}  (view: rerun {rrd})",
                              "figure": st.outputs / "figures" / f"contact_sheet_{tool}.png"}))
    return BabbleResult(st.main, arrays, meta, key, st.hit, st.run.run_id)
