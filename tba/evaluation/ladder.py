"""The forward-model ladder (docs/method.md, "The forward-model ladder"): how far each model
places the object at the end of a motion it is given, on held-out babbling of another seed,
per tool, in pixels beside "the object stays where it started".

Rungs, from the trivial answer up to the pipeline's body:

  stays     the object ends where it started
  nearest   the mean displacement of the k training motions nearest in joint trajectory
  reference a standard recurrent network over the joints and the object's start
            (tba/model/reference.py; a baseline, not the paper's model)
  position  the paper's MTRNN trained by the body's own code (mtrnn.*) with the object's
            recorded position as its image (two IO units in [0.1, 0.9]): no images
  readout   the true final frame's features read by the pixel readout: what the features allow
  body      the pipeline's body on the features at the tool's PB, as link (b) runs it

Every rung but the last two reads no image; those (IMAGE_FREE) are computed once per babbling
and shared by every body (the reference stage), the last two per body (the ladder stage).
Scores: on the motions that moved the object (at least ladder.moved_px) the median final
error and its ratio to "stays"; on the motions that never moved it (at most ladder.still_px
at any step) the median final error, how far a model places an object that stays put.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import torch

from tba.features import extractor as fx
from tba.features import readout
from tba.model import body_training, recognition, reference, teacher
from tba.model.mtrnn import MTRNN, Sizes, forward_model

# every rung, in the ladder's order, with what predicts the object's final position (a report's words)
WHAT = {"stays": "it stays where it started (trivial)", "nearest": "the nearest training motions (baseline)",
        "reference": "a reference GRU over the joints (baseline, not the paper's)",
        "position": "the paper's MTRNN on the recorded position, no images",
        "readout": "the true final frame's features, read", "body": "the body on the features at the tool's PB"}
RUNGS = tuple(WHAT)
WITH_IMAGES = ("readout", "body")  # body_rungs'
IMAGE_FREE = tuple(r for r in RUNGS if r not in WITH_IMAGES)  # IMAGE_FREE_RUNGS'


def frame(arrays: dict) -> np.ndarray:
    """(2,) the image's width and height in pixels: the object's (u, v) over it lies in [0, 1]."""
    h, w = arrays["images"].shape[-2:]
    return np.array([w, h], np.float32)


def joints(arrays: dict, seqs: np.ndarray) -> np.ndarray:
    """(S, T, J) the normalised joints of sequences `seqs`, as the body reads them."""
    return teacher.normalise_joints(arrays["joints"][seqs], arrays["joint_range"])


def stays(train: dict, seqs: np.ndarray, held: dict, cfg) -> np.ndarray:
    """(H, 2) px: every held-out object ends where it started."""
    return held["object_px"][:, 0]


def nearest(train: dict, seqs: np.ndarray, held: dict, cfg) -> np.ndarray:
    """(H, 2) px: start + the mean final displacement of the ladder.k training motions whose
    normalised joint trajectories are nearest (Euclidean over every step and joint)."""
    qt, qh = joints(train, seqs).reshape(len(seqs), -1), joints(held, np.arange(len(held["joints"])))
    qh = qh.reshape(len(qh), -1)
    d = (qh ** 2).sum(1)[:, None] - 2 * qh @ qt.T + (qt ** 2).sum(1)[None]  # (H, N) squared distances
    near = np.argsort(d, axis=1, kind="stable")[:, : cfg.ladder.k]  # (H, k)
    px = train["object_px"][seqs]
    shift = (px[:, -1] - px[:, 0])[near].mean(1)  # (H, 2)
    return held["object_px"][:, 0] + shift


def reference_net(train: dict, seqs: np.ndarray, held: dict, cfg) -> np.ndarray:
    """(H, 2) px: the reference network's final position, trained on the tool's training motions."""
    L, w = cfg.ladder, frame(train)
    net, _ = reference.train(joints(train, seqs), train["object_px"][seqs] / w, L.hidden, L.cell, L.epochs, L.lr,
                             L.seed)
    p = reference.predict(net, joints(held, np.arange(len(held["joints"]))), held["object_px"][:, 0] / w)
    return p[:, -1] * w


def position_teacher(arrays: dict, seqs: np.ndarray) -> torch.Tensor:
    """(S, T, 2 + J): the object's recorded (u, v) scaled into [0.1, 0.9], then the normalised
    joints: a teacher whose "image features" are the object's position itself."""
    pos = 0.1 + 0.8 * arrays["object_px"][seqs] / frame(arrays)
    return torch.from_numpy(np.concatenate([pos.astype(np.float32), joints(arrays, seqs)], -1))


def position_mtrnn(train: dict, seqs: np.ndarray, held: dict, cfg) -> np.ndarray:
    """(H, 2) px: the MTRNN of cfg.mtrnn (its sizes, training and model selection, with
    ladder.position_epochs) trained on the position teacher of the tool's training motions,
    then run as the forward model: Cs(0) recognised from the held-out motion's joints, the
    position units closed loop."""
    m = cfg.mtrnn.copy()
    if cfg.ladder.position_epochs is not None:
        m.body_epochs = cfg.ladder.position_epochs
    sizes = Sizes.of(m, 2, train["joints"].shape[-1])
    keep, aside = body_training.validation_split(seqs, m.validation_fraction if m.select_every else 0.0, m.seed)
    model, _, _ = body_training.train_body(m, sizes, position_teacher(train, keep),
                                           position_teacher(train, aside) if len(aside) else None,
                                           label="ladder: MTRNN on positions",
                                           object_xy=teacher.object_position(train, keep))
    xh = position_teacher(held, np.arange(len(held["joints"])))
    zero = torch.zeros(len(xh), sizes.pb)
    r = recognition.from_motion(model, xh, m.recognition_epochs, m.pb_lr, pb=zero, label="ladder: Cs(0) of the motions")
    with torch.no_grad():
        final = model(xh, r.cs0, zero, forward_model(sizes))[:, -1, :2].numpy()
    return (final - 0.1) / 0.8 * frame(held)


IMAGE_FREE_RUNGS = {"stays": stays, "nearest": nearest, "reference": reference_net, "position": position_mtrnn}


def body_rungs(model: MTRNN, ex: fx.Extractor, reader, pb: np.ndarray, held: dict, epochs: int,
               lr: float) -> dict[str, np.ndarray]:
    """{readout, body}: (H, 2) px each, for the held-out motions of one tool: the true final
    frame's features read, and the body's forward model at the tool's PB (pb,) (Cs(0)
    recognised from the joints, features closed loop), as link (b) runs it on goals."""
    x = teacher.make(ex, held, np.arange(len(held["joints"])))  # (H, T, io)
    pbs = torch.from_numpy(np.repeat(np.asarray(pb, np.float32)[None], len(x), 0))
    r = recognition.from_motion(model, x, epochs, lr, pb=pbs, label="ladder: Cs(0) of the motions")
    with torch.no_grad():
        final = model(x, r.cs0, pbs, forward_model(model.sizes))[:, -1, : model.sizes.features].numpy()
    return {"readout": readout.predict(reader, x[:, -1, : model.sizes.features].numpy()),
            "body": readout.predict(reader, final)}


def table(predictions: dict, held: dict, moved_px: float, still_px: float) -> pd.DataFrame:
    """One row per (tool, rung, held-out motion): its final error (px), how far the object
    really moved, and whether it counts as moved or still. predictions: tool -> rung -> (H, 2)."""
    rows = []
    for tool, by_rung in predictions.items():
        px = held[tool]["object_px"]  # (H, T, 2)
        shift = np.linalg.norm(px[:, -1] - px[:, 0], axis=-1)
        most = np.linalg.norm(px - px[:, :1], axis=-1).max(1)  # farthest it ever was from its start
        for rung, pred in by_rung.items():
            rows.append(pd.DataFrame({"tool": tool, "rung": rung, "motion": np.arange(len(px)),
                                      "error_px": np.linalg.norm(pred - px[:, -1], axis=-1),
                                      "displacement_px": shift, "moved": shift >= moved_px,
                                      "still": most <= still_px}))
    return pd.concat(rows, ignore_index=True)


def metrics(t: pd.DataFrame) -> dict[str, float]:
    """ladder.<rung>.{moved_px, moved_x_stays, still_px}.<tool|all> (medians; x stays: the
    ratio to "stays" on the same moved motions), ladder.<rung>.worst_x_stays (the worst tool's
    ratio), ladder.motions.{moved, still}.<tool|all> (how many each median is over)."""
    out = {}
    groups = [*t.groupby("tool", sort=False), ("all", t)]
    for tool, g in groups:
        first = g[g.rung == g.rung.iloc[0]]
        out[f"ladder.motions.moved.{tool}"] = float(first.moved.sum())
        out[f"ladder.motions.still.{tool}"] = float(first.still.sum())
        stays_px = g[(g.rung == "stays") & g.moved].error_px.median()
        for rung, r in g.groupby("rung", sort=False):
            moved = r[r.moved].error_px.median()
            out[f"ladder.{rung}.moved_px.{tool}"] = float(moved)
            out[f"ladder.{rung}.moved_x_stays.{tool}"] = float(moved / stays_px)
            out[f"ladder.{rung}.still_px.{tool}"] = float(r[r.still].error_px.median())
    for rung in dict.fromkeys(t.rung):
        out[f"ladder.{rung}.worst_x_stays"] = max(out[f"ladder.{rung}.moved_x_stays.{tool}"]
                                                  for tool in dict.fromkeys(t.tool))
    return out


def summary(t: pd.DataFrame) -> pd.DataFrame:
    """The ladder as a table a reader reads: one row per rung, moved px (x stays) and still px
    per tool and over all tools."""
    m = metrics(t)
    tools = [*dict.fromkeys(t.tool), "all"]
    rows = []
    for rung in dict.fromkeys(t.rung):
        row = {"rung": rung}
        for tool in tools:
            row[f"{tool} moved"] = f"{m[f'ladder.{rung}.moved_px.{tool}']:.2f} ({m[f'ladder.{rung}.moved_x_stays.{tool}']:.2f}x)"
            row[f"{tool} still"] = f"{m[f'ladder.{rung}.still_px.{tool}']:.2f}"
        rows.append(row)
    return pd.DataFrame(rows)


# what an evaluate run carries of each rung (eval.ladder.<rung>.<score>), and the report reads
LADDER_SCORES = ("moved_px.all", "moved_x_stays.all", "still_px.all", "worst_x_stays")


def headline(m: dict) -> dict[str, float]:
    """The ladder's numbers an evaluate run carries beside the chain (eval.ladder.*): every
    rung's moved px, ratio to stays and still px over all tools, and its worst tool's ratio."""
    keep = [f"ladder.{r}.{k}" for r in RUNGS for k in LADDER_SCORES]
    return {f"eval.{k}": m[k] for k in keep + ["ladder.motions.moved.all", "ladder.motions.still.all"] if k in m}
