"""A gated body model with parametric bias (beyond the paper; docs/method.md, "Body model"):
the MTRNN's IO units, PB nodes and training, with an LSTM or a GRU in place of its leaky
fast and slow context, the cells the paper's lab uses today (EIPL's SARNN is an LSTM).

It has mtrnn.fast hidden units and no slow context, so no per-sequence Cs(0): the state
starts at zero in every sequence and only PB (and, with mtrnn.start_input, the first frame)
tells sequences apart. Both enter every gate as a per-sequence constant, as PB enters the MTRNN:
    d = V pb + U x(0) + b                                        (B, G H), G gates of H units
LSTM (G = 4):
    [i, f, g, o] = W_x x_io(t) + W_h h(t-1) + d
    c(t) = sigma(f) c(t-1) + sigma(i) tanh(g),   h(t) = sigma(o) tanh(c(t))
GRU (G = 3):
    [r, z] = sigma(W_x x_io(t) + W_h h(t-1) + d)  (their rows)
    n = tanh(W_x,n x_io(t) + d_n + r (W_h,n h(t-1)))
    h(t) = (1 - z) n + z h(t-1)
and the IO units read the hidden state, logistic as the MTRNN's:
    y_io(t) = sigma(W_o h(t) + b_o)
(or, on the feature units, the displacement / residual forms of tba/model/mtrnn.py's unroll).
"""

from __future__ import annotations

import torch
import torch.nn as nn

from tba.model.mtrnn import Sizes, unroll

GATES = {"lstm": 4, "gru": 3}


class GatedPB(nn.Module):
    """Weights of the body (W_x, W_h, b, W_o, b_o, U) and of the PB nodes (V)."""

    def __init__(self, sizes: Sizes, generator: torch.Generator | None = None):
        super().__init__()
        if sizes.cell not in GATES:
            raise ValueError(f"gated cell {sizes.cell!r}: the gated cells are {', '.join(GATES)}")
        self.sizes = s = sizes
        H, G = s.fast, GATES[s.cell]
        bound = 1.0 / H**0.5  # torch.nn.LSTM / GRU's initial range
        rand = lambda *shape: (torch.rand(*shape, generator=generator) * 2 - 1) * bound  # noqa: E731
        self.W_x = nn.Parameter(rand(G * H, s.io))  # (G H, io)
        self.W_h = nn.Parameter(rand(G * H, H))  # (G H, H)
        self.b = nn.Parameter(torch.zeros(G * H))
        self.W_o = nn.Parameter(rand(s.io, H))  # (io, H) the IO units' readout
        self.b_o = nn.Parameter(torch.zeros(s.io))
        self.V = nn.Parameter(torch.zeros(G * H, s.pb))  # (G H, pb) PB weights; zero: PB starts inert
        self.U = nn.Parameter(torch.zeros(G * H, s.io)) if s.start_input else None  # (G H, io) first frame's

    def body_parameters(self) -> list[nn.Parameter]:
        return [self.W_x, self.W_h, self.b, self.W_o, self.b_o] + ([self.U] if self.U is not None else [])

    def begin(self, teacher: torch.Tensor, cs0: torch.Tensor, pb: torch.Tensor) -> tuple[tuple, torch.Tensor]:
        """(h(-1) = c(-1) = 0; the per-sequence drive d (B, G H)); Cs(0) is ignored (there is none)."""
        drive = pb @ self.V.T + self.b  # d = V pb + b
        if self.U is not None:
            drive = drive + teacher[:, 0] @ self.U.T  # ... + U x(0)
        h = teacher.new_zeros(len(teacher), self.sizes.fast)  # (B, H)
        return (h, torch.zeros_like(h)), drive

    def step(self, x_io: torch.Tensor, state: tuple, drive: torch.Tensor) -> tuple[tuple, torch.Tensor]:
        (h, c), H = state, self.sizes.fast
        if self.sizes.cell == "lstm":
            i, f, g, o = (x_io @ self.W_x.T + h @ self.W_h.T + drive).split(H, dim=1)  # 4 x (B, H)
            c = torch.sigmoid(f) * c + torch.sigmoid(i) * torch.tanh(g)  # c(t) = sigma(f) c(t-1) + sigma(i) tanh(g)
            h = torch.sigmoid(o) * torch.tanh(c)  # h(t) = sigma(o) tanh(c(t))
        else:
            xr, xz, xn = (x_io @ self.W_x.T + drive).split(H, dim=1)  # 3 x (B, H)
            hr, hz, hn = (h @ self.W_h.T).split(H, dim=1)
            r, z = torch.sigmoid(xr + hr), torch.sigmoid(xz + hz)
            n = torch.tanh(xn + r * hn)  # n = tanh(W_x,n x + d_n + r W_h,n h(t-1))
            h = (1 - z) * n + z * h  # h(t) = (1 - z) n + z h(t-1)
        return (h, c), torch.sigmoid(h @ self.W_o.T + self.b_o)  # y_io(t) = sigma(W_o h(t) + b_o)

    def forward(self, teacher: torch.Tensor, cs0: torch.Tensor, pb: torch.Tensor, feedback: float | torch.Tensor,
                steps: int | None = None) -> torch.Tensor:
        return unroll(self, teacher, cs0, pb, feedback, steps)
