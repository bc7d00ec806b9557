"""Artifact files: atomic writes and a deterministic, pickle-free array archive.

Every file a stage produces is written to a temporary name beside its destination and
renamed into place, so a reader sees either the whole file or none: a run killed
mid-write leaves only a `.tmp` file that nothing mistakes for a result.

Array archives are ordinary `.npz` files (a zip of `.npy` members, readable with
`numpy.load(path)`, no pickle) plus one member `__meta__.npy` holding UTF-8 JSON. They
are written with fixed member order and timestamps, so the same arrays give the same
bytes.
"""

from __future__ import annotations

import io
import json
import os
import tempfile
import zipfile
import zlib
from pathlib import Path
from typing import Callable

import numpy as np

META = "__meta__"
_EPOCH = (1980, 1, 1, 0, 0, 0)  # zip's earliest date: a constant, so archives are reproducible


class ArtifactError(ValueError):
    """A file that is missing, truncated or not what it claims to be."""


def atomic_write(path: str | os.PathLike, write: Callable[[io.BufferedWriter], None]) -> Path:
    """Call write(file) on a temporary file, fsync it and rename it to `path`."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        os.fchmod(fd, 0o666 & ~_umask())  # mkstemp's 0600 would hide a shared cache from its other users
        with os.fdopen(fd, "wb") as f:
            write(f)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def write_text(path: str | os.PathLike, text: str) -> Path:
    return atomic_write(path, lambda f: f.write(text.encode()))


def remove_stale_temporaries(directory: str | os.PathLike, recursive: bool = False) -> None:
    """Delete `.tmp` files that a killed writer left behind."""
    for p in Path(directory).glob("**/.*.tmp" if recursive else ".*.tmp"):
        p.unlink(missing_ok=True)


def _member(zf: zipfile.ZipFile, name: str, array: np.ndarray) -> None:
    buf = io.BytesIO()
    array = np.asarray(array)
    array = array if array.flags.c_contiguous else array.copy(order="C")  # (ascontiguousarray makes 0-d 1-d)
    np.lib.format.write_array(buf, array, allow_pickle=False)
    info = zipfile.ZipInfo(f"{name}.npy", date_time=_EPOCH)
    info.compress_type = zipfile.ZIP_DEFLATED
    info.external_attr = 0o644 << 16
    zf.writestr(info, buf.getvalue())


def save_arrays(path: str | os.PathLike, arrays: dict[str, np.ndarray], meta: dict) -> Path:
    """Write `arrays` and the JSON-able `meta` as one reproducible `.npz`, atomically."""
    for name, a in arrays.items():
        if np.asarray(a).dtype.hasobject:
            raise TypeError(f"array {name!r} holds Python objects; archives store plain arrays only")
    meta_bytes = np.frombuffer(json.dumps(meta, sort_keys=True).encode(), np.uint8)

    def write(f):
        with zipfile.ZipFile(f, "w") as zf:
            _member(zf, META, meta_bytes)
            for name in sorted(arrays):
                _member(zf, name, np.asarray(arrays[name]))

    return atomic_write(path, write)


def load_arrays(path: str | os.PathLike, what: str = "archive") -> tuple[dict[str, np.ndarray], dict]:
    """Read an archive written by save_arrays; ArtifactError names the file if it is bad."""
    path = Path(path)
    if not path.is_file():
        raise ArtifactError(f"{what} {path} does not exist")
    try:
        with np.load(path, allow_pickle=False) as npz:
            arrays = {name: npz[name] for name in npz.files}
    except (zipfile.BadZipFile, zlib.error, ValueError, OSError, EOFError, KeyError) as err:
        raise ArtifactError(f"{what} {path} is corrupt or truncated ({type(err).__name__}: {err}); "
                            f"delete it and rerun to regenerate it") from err
    if META not in arrays:
        raise ArtifactError(f"{what} {path} has no {META} member: not written by tba")
    try:
        meta = json.loads(arrays.pop(META).tobytes().decode())
    except (UnicodeDecodeError, json.JSONDecodeError) as err:
        raise ArtifactError(f"{what} {path} has unreadable metadata ({err})") from err
    return arrays, meta
