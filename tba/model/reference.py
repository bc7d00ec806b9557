"""A reference forward model (beyond the paper; a baseline, like the nearest training motion):
a standard recurrent network over a motion's joints that predicts where the object goes.

Not the paper's model: it reads no image, has no PB and is trained per tool. It says what
a plain recurrent network learns from the same babbling, so that the gap between it and the
paper's MTRNN is measured rather than guessed (docs/method.md, "The forward-model ladder").

    x(t)  = [q(t), p(0)]                 joints (J,) in [0, 1] and the object's start (2,) in frame widths
    h(t)  = GRU(x(t), h(t-1)), h(-1) = 0  (or an LSTM, ladder.cell)
    p(t)  = p(0) + W_o h(t) + b_o        the object's position, its displacement read out linearly
"""

from __future__ import annotations

import time

import numpy as np
import torch
import torch.nn as nn

CELLS = {"gru": nn.GRU, "lstm": nn.LSTM}


class Reference(nn.Module):
    def __init__(self, joints: int, hidden: int, cell: str = "gru"):
        super().__init__()
        if cell not in CELLS:
            raise ValueError(f"reference cell {cell!r}: the cells are {', '.join(CELLS)}")
        self.rnn = CELLS[cell](joints + 2, hidden, batch_first=True)
        self.head = nn.Linear(hidden, 2)

    def forward(self, q: torch.Tensor, start: torch.Tensor) -> torch.Tensor:
        """q (B, T, J) normalised joints, start (B, 2) the object's first position -> (B, T, 2)."""
        B, T, _ = q.shape
        x = torch.cat([q, start[:, None].expand(B, T, 2)], dim=-1)  # (B, T, J + 2): x(t) = [q(t), p(0)]
        h, _ = self.rnn(x)  # (B, T, hidden)
        return start[:, None] + self.head(h)  # p(t) = p(0) + W_o h(t) + b_o


def train(q: np.ndarray, position: np.ndarray, hidden: int, cell: str, epochs: int, lr: float,
          seed: int) -> tuple[Reference, list[dict]]:
    """A Reference fitted by full-batch Adam to recorded motions: q (B, T, J) normalised joints,
    position (B, T, 2) the object's recorded position in frame widths; the loss is the mean
    squared position error over every step,
        L = mean_{b,t} |p_hat(t) - p(t)|^2.
    Returns the network and its learning curve [{step, seconds, loss}] (every 100 epochs)."""
    with torch.random.fork_rng(devices=[]):  # the initial weights from `seed`, torch's global generator left as it was
        torch.manual_seed(seed)
        net = Reference(q.shape[-1], hidden, cell)
    qt, pt = torch.from_numpy(q).float(), torch.from_numpy(position).float()
    opt = torch.optim.Adam(net.parameters(), lr=lr)
    curve, start = [], time.perf_counter()
    for epoch in range(1, epochs + 1):
        opt.zero_grad(set_to_none=True)
        loss = ((net(qt, pt[:, 0]) - pt) ** 2).sum(-1).mean()  # (B, T, 2) -> L
        loss.backward()
        opt.step()
        if epoch % 100 == 0 or epoch == epochs:
            curve.append({"step": epoch, "seconds": time.perf_counter() - start, "loss": loss.item()})
    return net, curve


def predict(net: Reference, q: np.ndarray, start: np.ndarray) -> np.ndarray:
    """(B, T, 2) the object's predicted position for motions q (B, T, J) from starts (B, 2)."""
    with torch.no_grad():
        return net(torch.from_numpy(q).float(), torch.from_numpy(start).float()).numpy()
