"""Deep sand-glass autoencoder (docs/method.md, "Features"), as pure functions of a flat parameter vector.

Encoder 768 -> 1000 -> 500 -> 250 -> 25 and its mirror, logistic units, except the code
layer when it is linear (as in Martens' 2010 autoencoders) and the output, whose logistic
lives in the loss. The parameters live in one flat vector so that second-order optimisers
(hessian_free.py) can treat them as a point in R^n; the layout says which slice is which layer.
"""

from __future__ import annotations

import math

import torch

Layout = list[tuple[int, int]]  # (fan_in, fan_out) per layer


def layout(n_in: int, hidden: list[int], n_code: int) -> Layout:
    sizes = [n_in, *hidden, n_code, *reversed(hidden), n_in]
    return list(zip(sizes[:-1], sizes[1:]))


def activation(k: int, lay: Layout, linear_code: bool):
    """Layer k's nonlinearity: logistic, identity for a linear code layer, none at the output."""
    if k == len(lay) - 1 or (linear_code and k == len(lay) // 2 - 1):
        return lambda z: z
    return torch.sigmoid


def n_params(lay: Layout) -> int:
    return sum(i * o + o for i, o in lay)


def unflatten(theta: torch.Tensor, lay: Layout) -> list[tuple[torch.Tensor, torch.Tensor]]:
    """theta (P,) -> [(W (in, out), b (out,)), ...] as views."""
    out, k = [], 0
    for i, o in lay:
        W = theta[k:k + i * o].view(i, o)
        k += i * o
        b = theta[k:k + o]
        k += o
        out.append((W, b))
    return out


def init_params(lay: Layout, kind: str, generator: torch.Generator) -> torch.Tensor:
    """Martens' (2010) sparse init: each unit gets 15 nonzero N(0, 1) incoming weights,
    zero biases; or Glorot-uniform ("xavier")."""
    parts = []
    for i, o in lay:
        if kind == "sparse":
            W = torch.zeros(i, o)
            k = min(15, i)
            for unit in range(o):
                rows = torch.randperm(i, generator=generator)[:k]
                W[rows, unit] = torch.randn(k, generator=generator)
        elif kind == "xavier":
            a = math.sqrt(6.0 / (i + o))
            W = (torch.rand(i, o, generator=generator) * 2 - 1) * a
        else:
            raise ValueError(f"features.init must be 'sparse' or 'xavier', got {kind!r}")
        parts += [W.reshape(-1), torch.zeros(o)]
    return torch.cat(parts)


def flatten(layers: list[tuple[torch.Tensor, torch.Tensor]]) -> torch.Tensor:
    """[(W (in, out), b (out,)), ...] -> theta (P,): unflatten's inverse."""
    return torch.cat([p.reshape(-1) for W, b in layers for p in (W, b)])


def run_layers(theta, lay: Layout, h: torch.Tensor, linear_code: bool, first: int, last: int):
    """Layers first..last-1 applied to h: h_l = act_l(h_{l-1} W_l + b_l). theta is the flat
    vector or its unflattened [(W, b), ...]: a first-order optimiser trains the layers as
    separate tensors, since the backward of every view of one flat vector writes a gradient of
    the whole vector (2.6x the time per Adam step at batch 128, the same numbers)."""
    layers = unflatten(theta, lay) if isinstance(theta, torch.Tensor) else theta
    for k in range(first, last):
        W, b = layers[k]
        h = activation(k, lay, linear_code)(h @ W + b)
    return h


def encode(theta: torch.Tensor, lay: Layout, x: torch.Tensor, linear_code: bool = False) -> torch.Tensor:
    """x (B, 768) in [0, 1] -> code (B, 25): in (0, 1), or unbounded for a linear code layer."""
    return run_layers(theta, lay, x, linear_code, 0, len(lay) // 2)


def decode_logits(theta: torch.Tensor, lay: Layout, code: torch.Tensor, linear_code: bool = False) -> torch.Tensor:
    """code (B, 25) -> reconstruction logits (B, 768)."""
    return run_layers(theta, lay, code, linear_code, len(lay) // 2, len(lay))


def logits(theta, lay: Layout, x: torch.Tensor, linear_code: bool = False) -> torch.Tensor:
    """x (B, 768) -> reconstruction logits (B, 768); the reconstruction is sigmoid(logits):
    the output's nonlinearity lives in the matching loss."""
    return run_layers(theta, lay, x, linear_code, 0, len(lay))


OBJECT_LEVEL = 0.92  # brighter than the hand (0.85): only the white object's pixels (scene gray levels, method.md)


def loss_from_logits(z: torch.Tensor, x: torch.Tensor, object_weight: float = 0.0) -> torch.Tensor:
    """Cross-entropy of logistic outputs, summed over pixels, averaged over images: the
    matching loss of the logistic output, so its Gauss-Newton matrix is PSD (Martens 2010).
    With object_weight w, each pixel of the object (x > OBJECT_LEVEL) counts 1 + w times:
        L = sum_p (1 + w [x_p > OBJECT_LEVEL]) CE(z_p, x_p) / N"""
    weight = 1.0 + object_weight * (x > OBJECT_LEVEL).to(x) if object_weight > 0 else None
    return torch.nn.functional.binary_cross_entropy_with_logits(z, x, weight=weight, reduction="sum") / x.shape[0]


def loss(theta, lay: Layout, x: torch.Tensor, linear_code: bool = False, object_weight: float = 0.0) -> torch.Tensor:
    return loss_from_logits(logits(theta, lay, x, linear_code), x, object_weight)


def recon_mse(theta: torch.Tensor, lay: Layout, x: torch.Tensor, linear_code: bool = False,
              batch: int = 2048) -> float:
    """Mean squared pixel error of sigmoid(logits) against x (pixels in [0, 1])."""
    with torch.no_grad():
        err = sum(((torch.sigmoid(logits(theta, lay, x[s:s + batch], linear_code)) - x[s:s + batch]) ** 2).sum().item()
                  for s in range(0, len(x), batch))
    return err / x.numel()


def mean_squared_gradients(theta: torch.Tensor, lay: Layout, x: torch.Tensor, linear_code: bool = False) -> torch.Tensor:
    """diag(mean_i grad f_i ** 2), f_i the loss of image i, exactly and in one backward pass.

    For a layer z = h W + b, image i's gradient of W is the outer product h_i^T delta_i with
    delta_i = df_i/dz_i, so sum_i (h_i^T delta_i) ** 2 = (h ** 2)^T (delta ** 2) elementwise;
    per-image gradients (what hessian_free's generic version computes) are never formed.
    """
    t = theta.detach().requires_grad_(True)
    layers = unflatten(t, lay)
    hs, zs = [], []
    h = x
    for k, (W, b) in enumerate(layers):
        hs.append(h)
        z = h @ W + b
        zs.append(z)
        h = activation(k, lay, linear_code)(z)
    total = torch.nn.functional.binary_cross_entropy_with_logits(h, x, reduction="sum")  # sum_i f_i
    deltas = torch.autograd.grad(total, zs)  # row i of delta_l = d f_i / d z_l(i)
    parts = []
    for hl, dl in zip(hs, deltas):
        parts += [(hl.detach() ** 2).T @ dl**2, (dl**2).sum(0)]  # (in, out), (out,)
    return torch.cat([p.reshape(-1) for p in parts]) / len(x)
