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

    def begin(self, teacher: torch.Tensor, cs0: torch.Tensor, pb: torch.Tensor) -> tuple[tuple, tuple]:
        """(h(-1) = c(-1) = 0; the per-sequence inputs [pb, x(0)] and the weights that read them
        beside x_io, [W_x V U]); Cs(0) is ignored (there is none)."""
        const = [pb] + ([teacher[:, 0]] if self.U is not None else [])  # d = V pb + U x(0) + b: read as inputs
        w_ih = torch.cat([self.W_x, self.V] + ([self.U] if self.U is not None else []), dim=1)  # (G H, io + pb [+ io])
        h = teacher.new_zeros(len(teacher), self.sizes.fast)  # (B, H)
        return (h, torch.zeros_like(h)), (torch.cat(const, dim=1), w_ih)

    def step(self, x_io: torch.Tensor, state: tuple, const: tuple) -> tuple[tuple, torch.Tensor]:
        # torch's own cell ops (torch.lstm_cell, gru_cell: the equations above, one call a step
        # instead of a dozen from Python) on the input [x_io(t), pb, x(0)], so that
        # W_x x_io + V pb + U x(0) + b is their input product and bias
        (h, c), (ctx, w_ih) = state, const
        x = torch.cat([x_io, ctx], dim=1)  # (B, io + pb [+ io])
        if self.sizes.cell == "lstm":
            h, c = torch.lstm_cell(x, (h, c), w_ih, self.W_h, self.b, None)
        else:
            h = torch.gru_cell(x, h, w_ih, self.W_h, self.b, None)
        return (h, c), torch.sigmoid(torch.addmm(self.b_o, h, self.W_o.T))  # y_io(t) = sigma(W_o h(t) + b_o)

    def forward(self, teacher: torch.Tensor, cs0: torch.Tensor, pb: torch.Tensor, feedback: float | torch.Tensor,
                steps: int | None = None) -> torch.Tensor:
        return unroll(self, teacher, cs0, pb, feedback, steps)
