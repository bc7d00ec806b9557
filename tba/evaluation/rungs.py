"""The forward-model ladder's rungs that read no image (docs/method.md, "The forward-model
ladder"): each learns from one tool's training motions and predicts the final object position
(px) of its held-out motions. Scoring is tba/evaluation/ladder.py's, apart from these, so that
a change of the scores moves no cached prediction (the rungs stage's key hashes this module).
"""

from __future__ import annotations

import numpy as np
import torch

from tba.model import body_training, recognition, reference, teacher
from tba.model.mtrnn import Sizes, forward_model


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
