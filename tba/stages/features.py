"""Stage `features`: train (or find cached) the image feature extractor (docs/method.md, "Features").

Needs the babbling data of features.tools (trained on) and features.eval_tools (evaluated
only), which it runs or reuses through the babble stage. Held out of training: each trained
tool's held-out sequences of the one split (`split.*`), and every unseen tool. Logs the
reconstruction error per tool against the mean image's, the linear probe's object-position
error, the learning curve, reconstruction grids, the SOM's reference vectors and a Rerun
recording.

Two cache entries: the extractor (`cache/extractor/KEY/`, keyed by what trains it) and its
evaluation (`cache/features/KEY/`, keyed by the extractor and the evaluated data), so that
evaluating other tools never retrains.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Optional

import torch

from tba import artifacts, cache, tracking
from tba.config import Kind, keyed, select
from tba.features import evaluate as fe
from tba.features import extractor as fx
from tba.features import show
from tba.features import train
from tba.sim import signal
from tba.sim.dataset import partition
from tba.stages import babble as babble_stage
from tba.stages import graph, runner
from tba.stages.data import babble_all, load_data, tool_cfg
from tba.validate import validate

STAGE = "features"
EXTRACTOR = "extractor"
VERSION = 2



@dataclass
class FeaturesResult:
    extractor: fx.Extractor
    path: Path  # the extractor file
    cache_key: str  # the extractor's key: what downstream results depend on
    cache_hit: bool
    run_id: Optional[str]
    metrics: dict
    data: dict  # tool -> BabbleResult, trained and evaluated tools

    @property
    def arrays(self) -> dict:
        """tool -> its babbling arrays."""
        return {t: r.arrays for t, r in self.data.items()}


def babble_keys(cfg, names: list[str]) -> list[tuple[str, str]]:
    return [(t, babble_stage.cache_key(tool_cfg(cfg, t, "features.tools"))) for t in names]


def cache_key(cfg) -> str:
    """The extractor's key: what trains it, never what it is evaluated on."""
    f = cfg.features
    # the settings declared key="extractor", "extractor.KIND" or (a DNN's) "extractor.dnn.OPTIMIZER"
    fields = keyed(f"extractor.{f.kind.value}" + (f".{f.optimizer.value}" if f.kind == Kind.dnn else ""))
    return graph.memo(EXTRACTOR, cfg, lambda: cache.key(EXTRACTOR, VERSION, select(cfg, fields),
                                                        babble_keys(cfg, train.tools(cfg)[0]), [__name__]))


def eval_key(cfg) -> str:
    trained, unseen = train.tools(cfg)
    return graph.memo(STAGE, cfg, lambda: cache.key(STAGE, VERSION, {}, [("extractor", cache_key(cfg))]
                                                    + babble_keys(cfg, trained + unseen), [__name__]))


def extractor(cfg, data: dict, train_seqs: dict, heldout: dict) -> tuple[fx.Extractor, list[dict], bool]:
    """The trained extractor and its learning curve: from its cache entry, or trained into it."""
    entry = cache.entry(cfg.paths.cache, EXTRACTOR, cache_key(cfg))
    path = entry / "extractor.npz"
    with cache.lock(entry):
        if path.exists():
            return fx.load(path), json.loads((entry / "curve.json").read_text()), True
        artifacts.remove_stale_temporaries(entry)
        shape = (cfg.scene.camera.height, cfg.scene.camera.width)
        to_x = lambda t, s: fx.as_pixels(data[t].arrays["images"][s], shape)  # noqa: E731
        trained = list(train_seqs)
        ex, curve = train.extractor(cfg, torch.cat([to_x(t, train_seqs[t]) for t in trained]),
                           torch.cat([to_x(t, heldout[t]) for t in trained]))
        artifacts.write_text(entry / "curve.json", json.dumps(curve))
        fx.save(path, ex)
        return ex, curve, False


def load(cfg) -> Optional[FeaturesResult]:
    """The cached extractor and the data it was made from, without a run; None if absent."""
    path = cache.entry(cfg.paths.cache, EXTRACTOR, cache_key(cfg)) / "extractor.npz"
    if not path.exists():
        return None
    data = {t: babble_stage.load(tool_cfg(cfg, t)) for t in sum(train.tools(cfg), [])}
    if any(r is None for r in data.values()):
        return None
    return FeaturesResult(fx.load(path), path, cache_key(cfg), True, None, {}, data)


@graph.invocation
def run(cfg, quiet: bool = False, parent: Optional[str] = None) -> FeaturesResult:
    validate(cfg)
    f = cfg.features
    trained, unseen = train.tools(cfg)
    label = f"{f.kind.value}" + (f" / {f.optimizer.value}" if f.kind == Kind.dnn else "")
    with runner.begin(cfg, STAGE, eval_key(cfg), "evaluation.json", run_name=f"features-{f.kind.value}",
                      parent=parent) as st:
        tracking.set_tag(st.run, "tba.extractor_key", cache_key(cfg))
        data = load_data(cfg, trained + unseen, st.run.run_id) if st.hit else \
            babble_all(cfg, trained + unseen, st.run.run_id)
        arrays = {t: r.arrays for t, r in data.items()}
        train_seqs, heldout = train.split(cfg, arrays)
        ex, curve, _ = extractor(cfg, data, train_seqs, heldout)
        if not st.hit:
            id_split = {t: partition(arrays[t], cfg.split) for t in trained + unseen}
            metrics = fe.evaluate(ex, arrays, train_seqs, heldout, id_split)
            data_signal = signal.tool_signal(arrays)  # do the tools differ in this data at all?
            metrics.update(data_signal)
            artifacts.write_text(st.output("tables", "tool_signal.md"), signal.table(data_signal, trained + unseen))
            metrics.update(show.speed(ex, data[trained[0]].arrays["images"], curve, f))
            show.draw(st.output, st.run.run_id, ex, cfg, data, heldout, curve, label)
            st.save_metrics(metrics)
            artifacts.write_text(st.main, json.dumps({"extractor": cache_key(cfg), "tools": trained + unseen}))
        st.publish()
        tracking.log_curve(st.run, curve, "features.curve", ("train_loss", "heldout_mse", "seconds", "epochs", "rho",
                                                             "damping", "cg_iterations", "cg_stop", "accepted"))
    path = cache.entry(cfg.paths.cache, EXTRACTOR, cache_key(cfg)) / "extractor.npz"
    if not quiet:
        m = st.metrics
        rrd = st.outputs / "recordings" / "features.rrd"
        print(runner.summary(st, f"features {label}: {ex.n_features} features from {', '.join(trained)} images; "
                                 f"held-out recon mse {m['features.recon_mse.heldout']:.5f} (mean image "
                                 f"{m['features.mean_image_mse.heldout']:.5f}), unseen "
                                 f"{m.get('features.recon_mse.unseen', float('nan')):.5f}; object position "
                                 f"probe {m['features.object_pos_error_px']:.2f} px",
                             {"extractor": path, "recording": f"{rrd}  (view: rerun {rrd})"}))
    return FeaturesResult(ex, path, cache_key(cfg), st.hit, st.run.run_id, st.metrics, data)
