"""Stage `features`: train (or find cached) the image feature extractor (docs/method.md, "Features").

Reads the babbling data of features.tools (trained on) and features.eval_tools (evaluated
only). Held out of training: each trained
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

from tba import artifacts, cache, tracking
from tba.artifacts import ArtifactError
from tba.config import Kind, select
from tba.features import evaluate as fe
from tba.features import extractor as fx
from tba.features import show, train
from tba.schema import keyed
from tba.sim import pool as sim_pool
from tba.sim import signal
from tba.sim.dataset import partition
from tba.stages.entry import Entry
from tba.stages.stage import Stage
from tba.stages.data import tool_cfg

STAGE = "features"
EXTRACTOR = "extractor"
VERSION = 2
MAIN = "evaluation.json"
# the MLflow metrics of its run, by tool only in the run's metrics.csv (tracking.headline)
HEADLINE = ("features.*",)


def inputs(cfg) -> dict:
    trained, unseen = train.tools(cfg)
    return {t: ("babble", tool_cfg(cfg, t, "features.tools")) for t in trained + unseen}


def key(cfg, upstream: dict[str, str]) -> str:
    """The extractor's key, which results built on it depend on: what trains it, never what
    it is evaluated on."""
    f = cfg.features
    # the settings declared key="extractor", "extractor.KIND" or (a DNN's) "extractor.dnn.OPTIMIZER"
    fields = keyed(f"extractor.{f.kind.value}" + (f".{f.optimizer.value}" if f.kind == Kind.dnn else ""))
    return cache.key(EXTRACTOR, VERSION, select(cfg, fields), [(t, upstream[t]) for t in train.tools(cfg)[0]],
                     [__name__])


def entry_key(cfg, upstream: dict[str, str], extractor_key: str) -> str:
    """The evaluation's key: the extractor and every evaluated tool's data."""
    return cache.key(STAGE, VERSION, {}, [("extractor", extractor_key), *upstream.items()], [__name__])




def _label(f) -> str:
    return f"{f.kind.value}" + (f" / {f.optimizer.value}" if f.kind == Kind.dnn else "")


def compute(cfg, st: Entry, ins) -> None:
    trained, unseen = train.tools(cfg)
    with sim_pool.sharing(cfg.babble):  # the tools not yet babbled share one worker pool
        data = {t: ins[t] for t in trained + unseen}
    arrays = {t: r.arrays for t, r in data.items()}
    train_seqs, heldout = train.split(cfg, arrays)
    entry = cache.entry(cfg.paths.cache, EXTRACTOR, st.result_key)
    ex = train.cached_extractor(cfg, entry, data, train_seqs, heldout)
    curve = json.loads((entry / "curve.json").read_text())
    id_split = {t: partition(arrays[t], cfg.split) for t in trained + unseen}
    metrics = fe.evaluate(ex, arrays, train_seqs, heldout, id_split)
    data_signal = signal.tool_signal(arrays)  # do the tools differ in this data at all?
    metrics.update(data_signal)
    artifacts.write_text(st.output("tables", "tool_signal.md"), signal.table(data_signal, trained + unseen))
    metrics.update(show.speed(ex, data[trained[0]].arrays["images"], curve, cfg.features))
    show.draw(st.output, st.run.run_id, ex, cfg, data, heldout, curve, _label(cfg.features))
    st.save_metrics(metrics)
    artifacts.write_text(st.main, json.dumps({"extractor": entry.name, "tools": trained + unseen}))


def load(cfg, st: Entry, ins) -> train.FeaturesResult:
    entry = cache.entry(cfg.paths.cache, EXTRACTOR, st.result_key)
    if not (entry / "extractor.npz").exists():
        raise ArtifactError(f"the features entry {st.dir} was made by the extractor {entry}, which is gone: "
                            f"delete {st.dir} and rerun to retrain it")
    data = {t: ins[t] for t in ins}
    return train.FeaturesResult(fx.load(entry / "extractor.npz"), entry / "extractor.npz", entry.name, st.hit,
                                st.run_id, st.metrics, data, json.loads((entry / "curve.json").read_text()))


def run_name(cfg) -> str:
    return f"features-{cfg.features.kind.value}"


def log(cfg, st: Entry, r: train.FeaturesResult) -> None:
    tracking.set_tag(st.run, "tba.extractor_key", r.cache_key)
    # tba.features.extractor.load(mlflow.artifacts.download_artifacts("runs:/RUN_ID/model/extractor.npz"))
    tracking.log_artifact(st.run, r.path, "model")
    tracking.log_curve(st.run, r.curve, "features.curve", ("train_loss", "heldout_mse", "seconds", "epochs", "rho",
                                                           "damping", "cg_iterations", "cg_stop", "accepted"))


def summary(cfg, r: train.FeaturesResult, st: Entry) -> tuple[str, dict]:
    m, rrd = st.metrics, st.outputs / "recordings" / "features.rrd"
    return (f"features {_label(cfg.features)}: {r.extractor.n_features} features from "
            f"{', '.join(train.tools(cfg)[0])} images; held-out recon mse {m['features.recon_mse.heldout']:.5f} "
            f"(mean image {m['features.mean_image_mse.heldout']:.5f}), unseen "
            f"{m.get('features.recon_mse.unseen', float('nan')):.5f}; object position probe "
            f"{m['features.object_pos_error_px']:.2f} px",
            {"extractor": r.path, "recording": f"{rrd}  (view: rerun {rrd})"})


SPEC = Stage(STAGE, VERSION, MAIN, inputs=inputs, compute=compute, load=load,
             summary=summary, headline=HEADLINE, key=key, entry_key=entry_key, log=log, run_name=run_name)
