"""A trained feature extractor as a file: maps image batches to features in [0.1, 0.9].

`extract(ex, images)` takes uint8 images (..., H, W) and returns float32 features (..., F).
Each feature is mapped affinely so that its range on the training images becomes
[0.1, 0.9] (the paper's normalisation), fitted once and stored with the extractor; images
unlike the training ones may map slightly outside and are clipped to [0, 1], the range of
the MTRNN's logistic outputs.

File: a tba archive (`tba.artifacts`, a pickle-free `.npz`) with meta
`{format: "tba.features", version, kind: "dnn"|"som"|"spatial", image_shape, n_features, layout, tau,
linear_code, arch}`
and arrays `params` (DNN or spatial autoencoder parameters, flat, or the SOM's reference vectors), `lo`, `hi`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import torch

from tba.artifacts import ArtifactError, load_arrays, save_arrays
from tba.features import autoencoder, som, spatial

FORMAT = "tba.features"
VERSION = 2
LOW, HIGH = 0.1, 0.9


@dataclass
class Extractor:
    kind: str  # "dnn", "som" or "spatial"
    image_shape: tuple[int, int]  # (H, W)
    params: torch.Tensor  # DNN, spatial: flat parameters; SOM: reference vectors (K, H*W)
    layout: list  # DNN layer sizes, [] for a SOM
    tau: float  # SOM activation temperature, 0 for a DNN
    lo: torch.Tensor  # (F,) raw feature value mapped to LOW
    hi: torch.Tensor  # (F,) raw feature value mapped to HIGH
    linear_code: bool  # DNN: the code layer is linear (else logistic)
    arch: dict = field(default_factory=dict)  # spatial: what builds the network (spatial.arch)

    @property
    def n_features(self) -> int:
        return len(self.lo)


def as_pixels(images: np.ndarray | torch.Tensor, image_shape: tuple[int, int]) -> torch.Tensor:
    """uint8 (..., H, W) -> float32 (N, H*W) in [0, 1], refusing another image size."""
    shape = tuple(images.shape[-2:])
    if shape != tuple(image_shape):
        raise ValueError(f"this feature extractor was trained on {image_shape[0]}x{image_shape[1]} images, "
                         f"got {shape[0]}x{shape[1]}: train one for this size (tba stage=features with "
                         f"scene.camera.height={shape[0]} scene.camera.width={shape[1]})")
    x = torch.as_tensor(np.asarray(images)).reshape(-1, shape[0] * shape[1])
    return x.to(torch.float32) / 255.0


def raw_features(ex: Extractor, x: torch.Tensor, batch: int = 4096) -> torch.Tensor:
    """Pixels (N, H*W) -> the code layer's (DNN) or the map's (SOM) values, unnormalised."""
    net = spatial.build(ex.arch, ex.params) if ex.kind == "spatial" else None

    def one(xb):
        if ex.kind == "dnn":
            return autoencoder.encode(ex.params, ex.layout, xb, ex.linear_code)
        if net is not None:
            return net.encode(xb)
        return som.activations(xb, ex.params, ex.tau)

    with torch.no_grad():
        return torch.cat([one(x[s:s + batch]) for s in range(0, max(len(x), 1), batch)])


def fit(kind: str, params: torch.Tensor, layout: list, tau: float, image_shape, train_x: torch.Tensor,
        linear_code: bool = False, arch: dict | None = None) -> Extractor:
    """Fit the [0.1, 0.9] normalisation on the training images."""
    params = params.detach().cpu()
    ex = Extractor(kind, tuple(image_shape), params, layout, tau, torch.zeros(0), torch.zeros(0), linear_code,
                   arch or {})
    f = raw_features(ex, train_x.cpu())
    lo, hi = f.min(0).values, f.max(0).values
    ex.lo, ex.hi = lo, torch.where(hi - lo < 1e-6, lo + 1e-6, hi)  # a constant feature maps to LOW, not to inf
    return ex


def extract(ex: Extractor, images) -> np.ndarray:
    """uint8 images (..., H, W) -> float32 features (..., F) in [0, 1] (training range [0.1, 0.9])."""
    lead = tuple(images.shape[:-2])
    x = as_pixels(images, ex.image_shape)
    f = raw_features(ex, x)
    f = LOW + (HIGH - LOW) * (f - ex.lo) / (ex.hi - ex.lo)
    return f.clamp(0.0, 1.0).numpy().reshape(*lead, ex.n_features)


def reconstruct(ex: Extractor, images) -> np.ndarray:
    """uint8 images (..., H, W) -> reconstructions in [0, 1] of the same shape."""
    shape = np.asarray(images).shape
    x = as_pixels(images, ex.image_shape)
    with torch.no_grad():
        if ex.kind == "dnn":
            r = torch.sigmoid(autoencoder.logits(ex.params, ex.layout, x, ex.linear_code))
        elif ex.kind == "spatial":
            r = torch.sigmoid(spatial.build(ex.arch, ex.params)(x))
        else:
            r = som.reconstruct(x, ex.params, ex.tau)
    return r.numpy().reshape(shape)


def decode(ex: Extractor, features: np.ndarray) -> np.ndarray:
    """Normalised features (..., F) -> images (..., H, W) in [0, 1]: what the features say.

    Inverts the [0.1, 0.9] map, then runs the autoencoder's decoder half, or for a SOM
    averages the reference vectors by the (renormalised) activations."""
    f = torch.as_tensor(np.asarray(features, np.float32)).reshape(-1, ex.n_features)
    raw = ex.lo + (f - LOW) / (HIGH - LOW) * (ex.hi - ex.lo)
    with torch.no_grad():
        if ex.kind == "dnn":
            images = torch.sigmoid(autoencoder.decode_logits(ex.params, ex.layout, raw, ex.linear_code))
        elif ex.kind == "spatial":
            images = torch.sigmoid(spatial.build(ex.arch, ex.params).decode_logits(raw))
        else:
            a = raw.clamp_min(0)
            images = (a / a.sum(1, keepdim=True).clamp_min(1e-12)) @ ex.params
    return images.numpy().reshape(*np.shape(features)[:-1], *ex.image_shape)


def save(path: str | Path, ex: Extractor) -> Path:
    arrays = {"params": ex.params.numpy(), "lo": ex.lo.numpy(), "hi": ex.hi.numpy()}
    meta = {"format": FORMAT, "version": VERSION, "kind": ex.kind, "image_shape": list(ex.image_shape),
            "layout": [list(l) for l in ex.layout], "tau": ex.tau, "n_features": ex.n_features,
            "linear_code": ex.linear_code, "arch": ex.arch}
    return save_arrays(path, arrays, meta)


def load(path: str | Path) -> Extractor:
    arrays, meta = load_arrays(path, what="feature extractor")
    if meta.get("format") != FORMAT or meta.get("version") != VERSION:
        raise ArtifactError(f"{path} is not a tba feature extractor of version {VERSION} "
                            f"(format {meta.get('format')!r}, version {meta.get('version')!r})")
    return Extractor(meta["kind"], tuple(meta["image_shape"]), torch.from_numpy(arrays["params"]),
                     [tuple(l) for l in meta["layout"]], float(meta["tau"]),
                     torch.from_numpy(arrays["lo"]), torch.from_numpy(arrays["hi"]), bool(meta["linear_code"]),
                     meta.get("arch", {}))
