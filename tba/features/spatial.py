"""Spatial autoencoder (docs/method.md, "Features"): features that are where an image's parts are.

The paper's sand-glass DNN spends its 25 numbers on what most pixels show (the arm); the
3-pixel object hardly enters its loss, and its position read off the code misses by about as
much as the object moves. Here the code is made of image coordinates (Finn et al. 2016's
deep spatial autoencoder): convolutions give K feature maps, a spatial softmax turns each
into a distribution over pixels, and its mean (x, y) is a keypoint. The decoder draws a
Gaussian blob at every keypoint and convolves the K blobs back into the image, over a learned
background: an image can only be rebuilt by keypoints that sit on its moving parts, so one
follows the object.

    h = conv(x)                          (B, K, H, W)
    p_k(i) = softmax_i(h_k(i) / T)       over the H*W pixels, T learnt
    key_k = sum_i p_k(i) (u_i, v_i)      (B, K, 2), (u, v) in [-1, 1]
    blob_k(i) = exp(-|(u_i, v_i) - key_k|^2_px / (2 sigma^2))
    logits = conv(blob) + background     (B, 1, H, W)
"""

from __future__ import annotations

import torch
import torch.nn as nn


def arch(keypoints: int, channels: list[int], sigma_px: float, image_shape) -> dict:
    """What builds the network; stored with the extractor."""
    return {"keypoints": int(keypoints), "channels": [int(c) for c in channels], "sigma_px": float(sigma_px),
            "image_shape": [int(s) for s in image_shape]}


class SpatialAE(nn.Module):
    def __init__(self, keypoints: int, channels: list[int], sigma_px: float, image_shape):
        super().__init__()
        H, W = image_shape
        self.shape, self.k, self.sigma = (H, W), keypoints, sigma_px
        layers, c_in = [], 1
        for i, c in enumerate(channels):  # the first layer sees 5x5: the object is 3 px wide
            layers += [nn.Conv2d(c_in, c, 5 if i == 0 else 3, padding=2 if i == 0 else 1), nn.ReLU()]
            c_in = c
        self.enc = nn.Sequential(*layers, nn.Conv2d(c_in, keypoints, 3, padding=1))
        self.log_temp = nn.Parameter(torch.zeros(()))
        self.dec = nn.Sequential(nn.Conv2d(keypoints, channels[-1], 3, padding=1), nn.ReLU(),
                                 nn.Conv2d(channels[-1], 1, 3, padding=1))
        self.background = nn.Parameter(torch.zeros(1, 1, H, W))
        v, u = torch.meshgrid(torch.linspace(-1, 1, H), torch.linspace(-1, 1, W), indexing="ij")
        self.register_buffer("grid", torch.stack([u.reshape(-1), v.reshape(-1)], 1))  # (H*W, 2)
        # pixels per unit of (u, v), so that sigma is in pixels along both axes
        self.register_buffer("px_per_unit", torch.tensor([(W - 1) / 2, (H - 1) / 2]))

    def encode(self, x: torch.Tensor) -> torch.Tensor:
        """x (B, H*W) in [0, 1] -> keypoints (B, 2K) in [-1, 1], as (u_1, v_1, u_2, ...)."""
        h = self.enc(x.view(-1, 1, *self.shape)).flatten(2)  # (B, K, H*W)
        p = torch.softmax(h / self.log_temp.exp(), -1)
        return (p @ self.grid).flatten(1)  # (B, K, 2) -> (B, 2K)

    def decode_logits(self, code: torch.Tensor) -> torch.Tensor:
        """keypoints (B, 2K) -> reconstruction logits (B, H*W)."""
        key = code.view(len(code), self.k, 1, 2)
        d2 = (((self.grid - key) * self.px_per_unit) ** 2).sum(-1)  # (B, K, H*W), squared px
        blob = torch.exp(-d2 / (2 * self.sigma**2)).view(len(code), self.k, *self.shape)
        return (self.dec(blob) + self.background).flatten(1)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.decode_logits(self.encode(x))


def build(a: dict, params: torch.Tensor | None = None) -> SpatialAE:
    """The network of arch `a`, with the flat parameter vector `params` if given."""
    net = SpatialAE(a["keypoints"], a["channels"], a["sigma_px"], a["image_shape"])
    if params is not None:
        torch.nn.utils.vector_to_parameters(params.to(torch.float32), net.parameters())
    return net.eval()


def flat(net: SpatialAE) -> torch.Tensor:
    return torch.nn.utils.parameters_to_vector(net.parameters()).detach().cpu()
