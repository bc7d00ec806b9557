"""Self-organising map (Kohonen), the paper's baseline feature extractor.

A rows x cols grid of reference vectors w_k in image space, trained with the batch SOM rule
(deterministic, no learning rate): each iteration assigns every image to its best-matching
unit (BMU) and moves each w_k to the neighbourhood-weighted mean of the images,

    w_k = sum_i h(k, bmu_i) x_i / sum_i h(k, bmu_i),   h(k, c) = exp(-|r_k - r_c|^2 / (2 sigma^2)),

with sigma shrinking geometrically from sigma_start to sigma_end. The feature vector is the
map's activation pattern, a_k = softmax_k(-|x - w_k|^2 / tau), with tau the mean squared
BMU distance on the training images (the paper's exact activation is lost in its text: this is
our assumption); the activation-weighted reference vectors sum_k a_k w_k reconstruct x.
"""

from __future__ import annotations

import torch


def grid(rows: int, cols: int) -> torch.Tensor:
    """(rows*cols, 2) unit coordinates, row-major."""
    r, c = torch.meshgrid(torch.arange(rows, dtype=torch.float32), torch.arange(cols, dtype=torch.float32),
                          indexing="ij")
    return torch.stack([r.reshape(-1), c.reshape(-1)], dim=1)


def sq_distances(x: torch.Tensor, w: torch.Tensor) -> torch.Tensor:
    """x (N, D), w (K, D) -> |x_i - w_k|^2 (N, K)."""
    return (x.pow(2).sum(1, keepdim=True) - 2 * x @ w.T + w.pow(2).sum(1)).clamp_min(0)


def train(x: torch.Tensor, rows: int, cols: int, iterations: int, sigma_start: float, sigma_end: float,
          generator: torch.Generator, batch: int = 4096) -> tuple[torch.Tensor, float]:
    """Batch-SOM reference vectors (rows*cols, D) and the activation temperature tau."""
    coords = grid(rows, cols)
    unit_d2 = sq_distances(coords, coords)  # (K, K) squared grid distances
    w = x[torch.randperm(len(x), generator=generator)[: rows * cols]].clone()  # (K, D) random images
    if len(w) < rows * cols:
        raise ValueError(f"a {rows}x{cols} SOM needs at least {rows * cols} training images, got {len(x)}")
    sigma_start = sigma_start or max(rows, cols) / 2.0
    for it in range(iterations):
        frac = it / max(1, iterations - 1)
        sigma = sigma_start * (sigma_end / sigma_start) ** frac
        h = torch.exp(-unit_d2 / (2 * sigma**2))  # (K, K)
        num = torch.zeros_like(w)
        den = torch.zeros(len(w))
        for s in range(0, len(x), batch):
            xb = x[s:s + batch]
            bmu = sq_distances(xb, w).argmin(1)  # (B,)
            hb = h[:, bmu]  # (K, B) neighbourhood weight of each unit for each image
            num += hb @ xb
            den += hb.sum(1)
        w = num / den.clamp_min(1e-12)[:, None]
    tau = float(sq_distances(x, w).min(1).values.mean().clamp_min(1e-8))
    return w, tau


def activations(x: torch.Tensor, w: torch.Tensor, tau: float) -> torch.Tensor:
    """(N, D) -> (N, K): a_k = softmax_k(-|x - w_k|^2 / tau)."""
    return torch.softmax(-sq_distances(x, w) / tau, dim=1)


def reconstruct(x: torch.Tensor, w: torch.Tensor, tau: float) -> torch.Tensor:
    return activations(x, w, tau) @ w  # sum_k a_k w_k
