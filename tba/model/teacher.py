"""Teacher sequences: what the MTRNN reads and predicts, built from a babbling data set.

Each step is the image's features (already in [0.1, 0.9] on the training images, the
extractor's normalisation) followed by the moving joints scaled to [0, 1] by their ranges
(the paper's normalisation).
"""

from __future__ import annotations

import numpy as np
import torch

from tba.features import extractor as fx


def make(ex: fx.Extractor, arrays: dict, seqs: np.ndarray) -> torch.Tensor:
    """(len(seqs), T, F + J) float32: features then normalised joints of sequences `seqs`."""
    feats = fx.extract(ex, arrays["images"][seqs])  # (S, T, F)
    joints = normalise_joints(arrays["joints"][seqs], arrays["joint_range"])  # (S, T, J)
    return torch.from_numpy(np.concatenate([feats, joints], axis=-1))


def object_position(arrays: dict, seqs: np.ndarray) -> torch.Tensor:
    """(len(seqs), T, 2) the object's pixel position in every frame of sequences `seqs` over the
    frame's width, a keypoint's coordinates: the object loss's unit (mtrnn.object_weight)."""
    return torch.from_numpy(arrays["object_px"][seqs] / arrays["images"].shape[-1]).float()


def normalise_joints(joints: np.ndarray, joint_range: np.ndarray) -> np.ndarray:
    """Angles (..., J) in radians -> [0, 1] over each joint's range: q' = (q - lo) / (hi - lo)."""
    lo, hi = joint_range[:, 0], joint_range[:, 1]
    return ((joints - lo) / (hi - lo)).astype(np.float32)


def joint_angles(outputs: np.ndarray, joint_range: np.ndarray) -> np.ndarray:
    """The joint part (..., J) of normalised outputs back to radians: q = lo + q' (hi - lo)."""
    lo, hi = joint_range[:, 0], joint_range[:, 1]
    return (lo + np.asarray(outputs) * (hi - lo)).astype(np.float32)
