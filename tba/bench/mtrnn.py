"""Body training throughput: the MTRNN against torch's nn.RNN of the same total width, and
the gated bodies (mtrnn.cell=lstm, gru) against the MTRNN.

    python -m tba.bench.mtrnn [--batch 150] [--steps 30]

Prints sequence-steps per second of one training step (forward and backward, full BPTT)
of tba's MTRNN (IO 28, Cf 60, Cs 10, PB 5), of torch.nn.RNN with 98 tanh hidden units
on 28 inputs and a linear readout to 28 (the closest optimised peer), and of the gated
bodies of 60 units with the same IO and PB, measured side by side on the same batch, and
their ratios (a gated body's is its cost per epoch against the MTRNN's).
"""

from __future__ import annotations

import argparse
import dataclasses
import time

import torch

from tba.model import cells
from tba.model.mtrnn import MTRNN, Sizes, prediction_loss


def throughput(step, batch: int, steps: int, repeats: int) -> float:
    for _ in range(3):
        step()
    start = time.perf_counter()
    for _ in range(repeats):
        step()
    return batch * steps * repeats / (time.perf_counter() - start)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--batch", type=int, default=150)
    ap.add_argument("--steps", type=int, default=30)
    ap.add_argument("--repeats", type=int, default=50)
    args = ap.parse_args()
    B, T = args.batch, args.steps
    # the default body's sizes (tba/config.py, MTRNNConfig): 25 features + 3 joints
    sizes = Sizes(io=28, joints=3, fast=60, slow=10, pb=5, tau_io=1.0, tau_fast=1.0, tau_slow=70.0)
    gen = torch.Generator().manual_seed(0)
    teacher = torch.rand(B, T + 1, sizes.io, generator=gen)
    cs0 = torch.zeros(B, sizes.slow, requires_grad=True)
    pbv = torch.zeros(B, sizes.pb, requires_grad=True)
    model = MTRNN(sizes, gen)
    with torch.no_grad():
        model.V.normal_(0, 0.1, generator=gen)

    def ours():
        model.zero_grad(set_to_none=True)
        prediction_loss(model(teacher, cs0, pbv, 0.5), teacher).backward()

    rnn = torch.nn.RNN(sizes.io, sizes.n, batch_first=True)
    readout = torch.nn.Linear(sizes.n, sizes.io)

    def peer():
        rnn.zero_grad(set_to_none=True)
        readout.zero_grad(set_to_none=True)
        h, _ = rnn(teacher[:, :T])
        ((torch.sigmoid(readout(h)) - teacher[:, 1:]) ** 2).mean().backward()

    def gated(cell: str):
        body = cells.build(dataclasses.replace(sizes, cell=cell), gen)

        def step():
            body.zero_grad(set_to_none=True)
            prediction_loss(body(teacher, cs0, pbv, 0.5), teacher).backward()
        return step

    a = throughput(ours, B, T, args.repeats)
    b = throughput(peer, B, T, args.repeats)
    rates = {cell: throughput(gated(cell), B, T, args.repeats) for cell in ("gru", "lstm")}
    print(f"batch {B} x {T} steps, forward + backward, {torch.get_num_threads()} threads:")
    print(f"  tba MTRNN (98 nodes + 5 PB)     {a:10.0f} sequence-steps/s")
    print(f"  torch nn.RNN (98 hidden)        {b:10.0f} sequence-steps/s")
    print(f"  nn.RNN / MTRNN                  {b / a:10.2f} x (goal: within 2x)")
    for cell, r in rates.items():
        print(f"  tba {cell.upper()} body (60 + 5 PB)     {r:10.0f} sequence-steps/s: an epoch costs "
              f"{a / r:.2f} x the MTRNN's (goal: at most 1.5x)")


if __name__ == "__main__":
    main()
