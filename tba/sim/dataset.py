"""The babbling data set: one tool's sequences, as a pickle-free `.npz` file.

Load it with `tba.sim.dataset.load(path)` or plain `numpy.load(path)`. N sequences of T
samples, J moving joints, images H x W:

| array        | dtype   | shape          | meaning                                                  |
|--------------|---------|----------------|----------------------------------------------------------|
| joints       | float32 | (N, T, J)      | measured angles of the moving joints (rad)               |
| targets      | float32 | (N, T, J)      | servo set-points at the samples (rad)                    |
| images       | uint8   | (N, T, H, W)   | grayscale head-camera frames, 0 = black                  |
| object_pos   | float32 | (N, T, 3)      | object centre in the world (m); evaluation only          |
| object_quat  | float32 | (N, T, 4)      | object orientation (w, x, y, z); evaluation only         |
| object_px    | float32 | (N, T, 2)      | object centre projected into the image (u right, v down) |
| contact      | bool    | (N, T)         | hand or tool touched the object since the last sample    |
| contact_parts| uint16  | (N, T)         | which: bit 0 the hand, bit i + 1 tool segment i          |
| waypoints    | float32 | (N, P+1, J)    | initial pose and the P random poses of each sequence     |
| pose_index   | int16   | (N,)           | which initial pose the sequence started from             |
| joint_range  | float32 | (J, 2)         | the moving joints' ranges, for normalisation to [0, 1]   |
| tool_segments| int16   | ()             | the tool's segment count (0: the bare hand)              |

The `__meta__` member is JSON: `format` ("tba.babble"), `version`, `tool`, `joint_names`,
`sample_period_s`, `cache_key` and `config` (the resolved config that produced the file).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from tba.artifacts import ArtifactError, load_arrays, save_arrays

FORMAT = "tba.babble"
VERSION = 2
# array -> (dtype, number of dimensions)
SCHEMA = {
    "joints": ("float32", 3),
    "targets": ("float32", 3),
    "images": ("uint8", 4),
    "object_pos": ("float32", 3),
    "object_quat": ("float32", 3),
    "object_px": ("float32", 3),
    "contact": ("bool", 2),
    "contact_parts": ("uint16", 2),
    "waypoints": ("float32", 3),
    "pose_index": ("int16", 1),
    "joint_range": ("float32", 2),
    "tool_segments": ("int16", 0),
}


def save(path: str | Path, arrays: dict[str, np.ndarray], meta: dict) -> Path:
    arrays = {k: np.asarray(arrays[k]).astype(dt, copy=False) for k, (dt, _) in SCHEMA.items()}
    _check(Path(path), arrays)
    return save_arrays(path, arrays, {**meta, "format": FORMAT, "version": VERSION})


def load(path: str | Path) -> tuple[dict[str, np.ndarray], dict]:
    """(arrays, meta); ArtifactError with the file's name if it is not a valid data set."""
    path = Path(path)
    arrays, meta = load_arrays(path, what="babbling data set")
    if meta.get("format") != FORMAT:
        raise ArtifactError(f"{path} is a {meta.get('format')!r} file, not a babbling data set")
    if meta.get("version") != VERSION:
        raise ArtifactError(f"{path} is babbling data set version {meta.get('version')}; this tba reads "
                            f"version {VERSION}: delete it and rerun to regenerate")
    _check(path, arrays)
    return arrays, meta


def _check(path: Path, arrays: dict[str, np.ndarray]) -> None:
    missing = sorted(set(SCHEMA) - set(arrays))
    if missing:
        raise ArtifactError(f"babbling data set {path} lacks arrays {missing}")
    for name, (dtype, ndim) in SCHEMA.items():
        a = arrays[name]
        if str(a.dtype) != dtype or a.ndim != ndim:
            raise ArtifactError(f"babbling data set {path}: {name} is {a.dtype}{list(a.shape)}, "
                                f"expected {dtype} with {ndim} dimensions")
    n, t = arrays["joints"].shape[:2]
    for name in ("targets", "images", "object_pos", "object_quat", "object_px", "contact", "contact_parts"):
        if arrays[name].shape[:2] != (n, t):
            raise ArtifactError(f"babbling data set {path}: {name} has shape {list(arrays[name].shape)}, "
                                f"not {n} sequences x {t} samples like joints")


def split_sequences(n: int, fraction: float, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """Sequence indices (train, held-out) of n sequences, a seeded shuffle: at least one held out."""
    order = np.random.default_rng([seed, n]).permutation(n)
    k = max(1, int(round(fraction * n)))
    return np.sort(order[k:]), np.sort(order[:k])


DISTINCTIVE = ~np.uint16(0b11)  # contact bits of tool segments 1, 2, ...: not the hand, not the shaft
HAND = np.uint16(1)


def displacement_px(arrays: dict) -> np.ndarray:
    """(N,) how far each sequence moved the object, start to end, in image pixels."""
    return np.linalg.norm(arrays["object_px"][:, -1] - arrays["object_px"][:, 0], axis=-1)


def purposeful(arrays: dict, min_px: float) -> np.ndarray:
    """(N,) bool, the paper's "purposeful" babbling (Fig. 14): the tool's distinctive part
    touched the object (any segment after the first, the shaft; for the bare hand, the hand),
    or hand or tool touched it and moved it at least `min_px` pixels."""
    parts = np.bitwise_or.reduce(arrays["contact_parts"], axis=1)  # (N,) everything that touched
    bare = int(arrays["tool_segments"]) == 0
    distinctive = (parts & (HAND if bare else DISTINCTIVE)) > 0
    return distinctive | ((parts > 0) & (displacement_px(arrays) >= min_px))


def selected(arrays: dict, babble) -> np.ndarray:
    """Indices of the sequences the MTRNN learns from under babble.select: all, or the
    purposeful ones (babble.select=contact, threshold babble.select_min_px)."""
    if babble is not None and babble.select == "contact":
        return np.flatnonzero(purposeful(arrays, babble.select_min_px))
    return np.arange(arrays["joints"].shape[0])


def partition(arrays: dict, split, babble=None) -> tuple[np.ndarray, np.ndarray]:
    """(train, held-out) babbling indices of one data set: the config's one split (`split`:
    heldout_fraction and seed, over raw babbling indices), intersected with the selection
    of `babble` (babble.select; None: all sequences).

    Every stage calls this, so a sequence held out anywhere is held out everywhere."""
    n = arrays["joints"].shape[0]
    train, held = split_sequences(n, split.heldout_fraction, split.seed)
    keep = selected(arrays, babble)
    return np.intersect1d(train, keep), np.intersect1d(held, keep)


def summarize(arrays: dict[str, np.ndarray]) -> dict[str, float]:
    """The data set's metrics, named as MLflow logs them (a function of the data alone)."""
    n, t = arrays["joints"].shape[:2]
    touched = arrays["contact"].any(axis=1)  # (N,)
    shift = displacement_px(arrays)  # (N,) final displacement in pixels
    moved = shift >= 1.0
    parts = np.bitwise_or.reduce(arrays["contact_parts"], axis=1)  # (N,) what touched it in the sequence
    m = {
        "babble.sequences": n,
        "babble.frames": n * t,
        "babble.contact_fraction": touched.mean(),
        "babble.hand_contact_fraction": (parts & 1 > 0).mean(),
        "babble.distinctive_contact_fraction": (parts & DISTINCTIVE > 0).mean(),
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
