"""Stage `body`: the MTRNN body model learnt from bare-hand babbling (DESIGN.md section 6).

Runs or reuses the features stage (which runs or reuses babbling), turns each bare-hand
sequence into a teacher sequence (image features in [0.1, 0.9] next to joints normalised
to [0, 1]), holds out a seeded share of sequences and trains W, b and every training
sequence's Cs(0) by BPTT. Held-out sequences get their Cs(0) by recognition (weights
fixed), then are scored open loop (feedback 0) and closed loop (feedback 1).
"""

from __future__ import annotations

import dataclasses
import json
from dataclasses import dataclass
from pathlib import Path
from typing import Optional

import numpy as np
import torch

from tba import artifacts, cache, figures, tracking
from tba.artifacts import ArtifactError, load_arrays, save_arrays
from tba.config import ConfigError, to_container
from tba.features import extractor as fx
from tba.model import fit
from tba.model.mtrnn import MTRNN, Sizes, load_state, sizes_dict, state_arrays
from tba.sim.dataset import split_sequences
from tba.stages import features as features_stage

STAGE = "body"
VERSION = 1
FORMAT = "tba.mtrnn"


@dataclass
class BodyResult:
    model: MTRNN
    cs0: torch.Tensor  # (N_train, slow) learnt initial states of the training sequences
    cs0_by_sequence: np.ndarray  # (N_babbled, slow) Cs(0) of every bare-hand sequence: learnt or recognised
    path: Path
    cache_key: str
    cache_hit: bool
    run_id: str
    metrics: dict
    features: "features_stage.FeaturesResult"


def sizes(cfg) -> Sizes:
    joints = sum(1 for j in cfg.scene.arm.joints if j.moving)
    rest = {f.name: cfg.mtrnn[f.name] for f in dataclasses.fields(Sizes) if f.name != "io"}
    return Sizes(io=cfg.features.n_features + joints, **rest)


def validate(cfg) -> None:
    m = cfg.mtrnn
    for key in ("fast", "slow", "pb"):
        if m[key] < 1:
            raise ConfigError(f"mtrnn.{key} must be >= 1, got {m[key]}")
    for key in ("tau_io", "tau_fast", "tau_slow"):
        if not m[key] >= 1:
            raise ConfigError(f"mtrnn.{key} must be >= 1 (a time constant in steps), got {m[key]}")
    if not 0.0 <= m.feedback < 1.0:
        raise ConfigError(f"mtrnn.feedback must lie in [0, 1) for training, got {m.feedback}")
    if cfg.babble.select not in ("all", "contact"):
        raise ConfigError(f"babble.select must be 'all' or 'contact', got {cfg.babble.select!r}")
    features_stage.validate(cfg)


def selected(arrays: dict, select: str) -> np.ndarray:
    """Indices of the sequences a stage learns from: all, or those with a touch (Fig 14)."""
    if select == "contact":
        return np.flatnonzero(arrays["contact"].any(axis=1))
    return np.arange(arrays["joints"].shape[0])


def teacher(ex: fx.Extractor, arrays: dict, seqs: np.ndarray) -> torch.Tensor:
    """(len(seqs), T, F + J): features in [0.1, 0.9] then joints scaled to [0, 1]."""
    feats = fx.extract(ex, arrays["images"][seqs])  # (S, T, F)
    lo, hi = arrays["joint_range"][:, 0], arrays["joint_range"][:, 1]
    joints = (arrays["joints"][seqs] - lo) / (hi - lo)  # (S, T, J)
    return torch.from_numpy(np.concatenate([feats, joints.astype(np.float32)], axis=-1))


def recognise(model: MTRNN, data: torch.Tensor, cfg, with_pb: bool,
              cs0: Optional[torch.Tensor] = None) -> tuple[torch.Tensor, torch.Tensor, list]:
    """Fit each sequence's PB and Cs(0) with every weight fixed; a given `cs0` stays fixed."""
    s, m = model.sizes, cfg.mtrnn
    fixed_cs0 = cs0 is not None
    cs0 = cs0.clone() if fixed_cs0 else torch.zeros(len(data), s.slow)
    pb = torch.zeros(len(data), s.pb)
    train = ([] if fixed_cs0 else [cs0]) + ([pb] if with_pb else [])
    curve = fit.fit(model, data, cs0, pb, train, m.feedback, m.recognition_epochs, m.pb_lr) if train else []
    return cs0.detach(), pb.detach(), curve


def save_checkpoint(path: Path, model: MTRNN, extra: dict[str, np.ndarray], meta: dict) -> Path:
    return save_arrays(path, {**state_arrays(model), **extra},
                       {"format": FORMAT, "version": VERSION, "sizes": sizes_dict(model.sizes), **meta})


def load_checkpoint(path: Path, model: MTRNN) -> tuple[dict, dict]:
    arrays, meta = load_arrays(path, what="MTRNN checkpoint")
    if meta.get("format") != FORMAT:
        raise ArtifactError(f"{path} is not an MTRNN checkpoint (format {meta.get('format')!r})")
    load_state(model, arrays, meta["sizes"], path)
    return arrays, meta


def cache_key(cfg, feat_key: str, babble_key: str) -> str:
    m = to_container(cfg.mtrnn)
    for k in ("pb_epochs", "pb_lr", "pb_tools", "recognize_tools", "record_sequences", "tools_cs0"):  # the tools stage's
        m.pop(k)
    return cache.key(STAGE, VERSION, {"mtrnn": m, "select": cfg.babble.select, "features": feat_key,
                                      "bare": babble_key})


def run(cfg, quiet: bool = False, parent: Optional[str] = None) -> BodyResult:
    validate(cfg)
    m = cfg.mtrnn
    feat = features_stage.run(cfg, quiet=True, parent=parent)
    if "bare" not in feat.data:
        raise ConfigError("the body model learns from bare-hand babbling: features.tools must include 'bare'")
    bare = feat.data["bare"]
    key = cache_key(cfg, feat.cache_key, bare.cache_key)
    entry = cache.entry(cfg.paths.cache, STAGE, key)
    path = entry / "body.npz"
    seqs = selected(bare.arrays, cfg.babble.select)
    if len(seqs) < 2:
        raise ConfigError(f"babble.select={cfg.babble.select} leaves {len(seqs)} bare-hand sequences: babble more")
    tr, he = split_sequences(len(seqs), m.heldout_fraction, m.seed)
    data = teacher(feat.extractor, bare.arrays, seqs)
    train_x, held_x = data[tr], data[he]
    torch.manual_seed(m.seed)
    model = MTRNN(sizes(cfg), torch.Generator().manual_seed(m.seed))
    with tracking.stage_run(cfg, STAGE, key, tool="bare", run_name="body", parent=parent) as sr:
        hit = path.exists()
        if hit:
            arrays, _ = load_checkpoint(path, model)
            cs0 = torch.from_numpy(arrays["cs0"])
            curve = json.loads((entry / "curve.json").read_text())
        else:
            artifacts.remove_stale_temporaries(entry)
            cs0 = torch.zeros(len(train_x), model.sizes.slow)
            zero_pb = torch.zeros(len(train_x), model.sizes.pb)

            def report(row):
                tracking.log_metrics(sr, {"body.curve.loss": row["loss"]}, step=row["step"])
                if row["step"] % 500 == 0:
                    print(f"  body: epoch {row['step']}, {row['seconds']:.1f} s, loss {row['loss']:.5f}", flush=True)

            curve = fit.fit(model, train_x, cs0, zero_pb, [*model.body_parameters(), cs0], m.feedback,
                            m.body_epochs, m.lr, report)
            artifacts.write_text(entry / "curve.json", json.dumps(curve))
            save_checkpoint(path, model, {"cs0": cs0.detach().numpy()}, {"cache_key": key})
        cs0 = cs0.detach()
        zero = lambda n: torch.zeros(n, model.sizes.pb)  # noqa: E731
        held_cs0, _, _ = recognise(model, held_x, cfg, with_pb=False)
        # Cs(0) of every babbled bare-hand sequence, for the tools phase to reuse
        by_seq = np.zeros((bare.arrays["joints"].shape[0], model.sizes.slow), np.float32)
        by_seq[seqs[tr]] = cs0.numpy()
        by_seq[seqs[he]] = held_cs0.numpy()
        rest = np.setdiff1d(np.arange(len(by_seq)), seqs)
        if len(rest):
            by_seq[rest] = recognise(model, teacher(feat.extractor, bare.arrays, rest), cfg, with_pb=False)[0].numpy()
        metrics = {
            "body.train_mse": fit.mse(model, train_x, cs0, zero(len(train_x)), m.feedback),
            "body.train_mse.open_loop": fit.mse(model, train_x, cs0, zero(len(train_x)), 0.0),
            "body.heldout_mse.open_loop": fit.mse(model, held_x, held_cs0, zero(len(held_x)), 0.0),
            "body.heldout_mse.closed_loop": fit.mse(model, held_x, held_cs0, zero(len(held_x)), 1.0),
            "body.train_seconds": curve[-1]["seconds"],
            "body.sequences": float(len(seqs)),
        }
        metrics["body.heldout_mse"] = metrics["body.heldout_mse.open_loop"]  # the headline number
        sr.client.set_tag(sr.run_id, "tba.cache_hit", str(hit).lower())
        tracking.log_metrics(sr, metrics)
        fig = curve_figure(sr.files / "body_learning_curve.png", curve)
        tracking.log_artifact(sr, fig, "figures")
        rrd = record(sr.files / "body.rrd", model, feat.extractor, held_x, held_cs0, m.record_sequences, sr.run_id)
        tracking.log_artifact(sr, rrd, "recordings")
    if not quiet:
        print(f"body: MTRNN {model.sizes.n} nodes + {model.sizes.pb} PB on {len(tr)} bare-hand sequences"
              f"{' (cache hit)' if hit else ''}; held-out mse open loop {metrics['body.heldout_mse.open_loop']:.5f}, "
              f"closed loop {metrics['body.heldout_mse.closed_loop']:.5f}")
        print(f"  checkpoint {path}")
        print(f"  MLflow     {tracking.describe(sr)}")
        print(f"  recording  {rrd}  (view: rerun {rrd})")
    return BodyResult(model, cs0, by_seq, path, key, hit, sr.run_id, metrics, feat)


def curve_figure(path: Path, curve: list[dict]) -> Path:
    plt = figures.pyplot()
    fig, ax = plt.subplots(figsize=(5, 3.2))
    ax.plot([r["step"] for r in curve], [r["loss"] for r in curve])
    ax.set_xlabel("epoch")
    ax.set_ylabel("training prediction MSE")
    ax.set_yscale("log")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    return figures.save_figure(path, fig)


def record(path: Path, model: MTRNN, ex: fx.Extractor, data: torch.Tensor, cs0: torch.Tensor, n: int,
           run_id: str, pb: Optional[torch.Tensor] = None, name: str = "body") -> Path:
    """Predicted vs actual: decoded images and joints, open and closed loop."""
    import rerun as rr

    from tba.recording import close_recording, open_recording

    F = ex.n_features
    pb = torch.zeros(len(data), model.sizes.pb) if pb is None else pb
    with torch.no_grad():
        preds = {"open_loop": model(data[:n], cs0[:n], pb[:n], 0.0), "closed_loop": model(data[:n], cs0[:n], pb[:n], 1.0)}
    rec = open_recording(path, run_id, name)
    try:
        for i in range(min(n, len(data))):
            actual = fx.decode(ex, data[i, :, :F].numpy())
            decoded = {k: fx.decode(ex, v[i, :, :F].numpy()) for k, v in preds.items()}
            for t in range(data.shape[1] - 1):
                rec.set_time("frame", sequence=i * data.shape[1] + t + 1)
                rec.log("actual/image", rr.Image(figures.to_uint8(actual[t + 1])))
                for k in preds:
                    rec.log(f"{k}/image", rr.Image(figures.to_uint8(decoded[k][t])))
                for j in range(data.shape[2] - F):
                    rec.log(f"joints/{j}/actual", rr.Scalars(float(data[i, t + 1, F + j])))
                    for k, v in preds.items():
                        rec.log(f"joints/{j}/{k}", rr.Scalars(float(v[i, t, F + j])))
    finally:
        close_recording(rec)
    return path
