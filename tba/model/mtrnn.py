"""Multiple-timescale RNN with parametric bias (docs/method.md, "Body model"), nanoGPT-style.

Neuron groups, in this order along the state vector:
  IO (image features + joints, tau_io) | fast context Cf (tau_fast) | slow context Cs (tau_slow)
(their sizes and time constants: MTRNNConfig in tba/config.py) and PB nodes: per-sequence
constants that feed the network through their own weights. The loop over time, with the IO
feedback and the feature units' output forms below, is `unroll`, which a gated cell
(tba/model/gated.py) shares.

Forward step for neuron i (leaky integrator, logistic output):
    u_i(t) = (1 - 1/tau_i) u_i(t-1) + (1/tau_i) (sum_j w_ij x_j(t) + sum_k v_ik pb_k + b_i)
    y_i(t) = sigmoid(u_i(t))
or, with residual features (mtrnn.residual, beyond the paper), a feature unit predicts its change:
    y_f(t) = x_f(t) + sigmoid(u_f(t)) - 1/2
so that "nothing moves" is what an untrained unit predicts, not a value it must learn to hold;
or, with mtrnn.displacement (beyond the paper), its change since the first frame,
    y_f(t) = x_f(0) + sigmoid(u_f(t)) - 1/2
so that an error made at one step is not carried into every later one (a reference recurrent
network's readout, p(t) = p(0) + W_o h(t), tba/model/reference.py). With mtrnn.start_input
(beyond the paper) every unit also reads the first frame through its own weights U, a
per-sequence constant like PB: sum_j w_ij x_j(t) + sum_k v_ik pb_k + sum_j u_ij x_j(0) + b_i.
The inputs x(t) are the IO input and the context outputs of the previous step:
    x_io(t) = (1 - a) teacher(t) + a y_io(t-1)      (a: feedback rate; a = 1 is closed loop)
    x_c(t)  = y_c(t-1)
The rate a is one number or one per IO unit: a = 1 on the features and 0 on the joints runs
the model as a forward model, the motion given and the image predicted from it.
and y_io(t) predicts teacher(t+1). Connectivity follows Yamashita & Tani (2008): IO <-> Cf,
Cf <-> Cs, each group to itself; IO and Cs are not connected directly. Every sequence has
its own initial slow-context potential Cs(0) (learned; or zero in every sequence with
zero_cs0, EIPL's way; or u_s(0) = E x(0), encoded from the first frame, with cs0_encoder) and
its own PB vector.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import torch
import torch.nn as nn


@dataclass(frozen=True)
class Sizes:
    """Group sizes and time constants (their defaults: MTRNNConfig in tba/config.py)."""

    io: int  # image features + moving joints
    joints: int  # the last `joints` IO units are joint angles
    fast: int
    slow: int
    pb: int
    tau_io: float
    tau_fast: float
    tau_slow: float
    residual: bool = False  # feature units predict their change (y_f = x_f + sigma(u_f) - 1/2)
    zero_cs0: bool = False  # u_s(0) = 0 in every sequence: the Cs(0) passed in is ignored
    cs0_encoder: bool = False  # u_s(0) = E x(0), E learnt with W, b: the Cs(0) passed in is ignored
    displacement: bool = False  # feature units predict their change since the first frame (y_f = x_f(0) + sigma(u_f) - 1/2)
    start_input: bool = False  # every unit reads the first frame through weights U (n, io), learnt with W, b
    cell: str = "mtrnn"  # the recurrent cell: the paper's leaky MTRNN, or a gated one (lstm, gru: tba/model/gated.py)

    @classmethod
    def from_config(cls, cfg) -> "Sizes":
        """IO from the feature count and the moving joints; the rest from mtrnn.* by name."""
        joints = sum(1 for j in cfg.scene.arm.joints if j.moving)
        return cls.of(cfg.mtrnn, cfg.features.n_features, joints)

    @classmethod
    def of(cls, m, features: int, joints: int) -> "Sizes":
        """`features` image features and `joints` joints in IO; the rest from the mtrnn config m by name."""
        rest = {f.name: getattr(m[f.name], "value", m[f.name])  # an enum setting (cell) by its name
                for f in dataclasses.fields(cls) if f.name not in ("io", "joints")}
        return cls(io=features + joints, joints=joints, **rest)

    @property
    def features(self) -> int:  # IO units that are image features (the first ones)
        return self.io - self.joints

    @property
    def ignores_cs0(self) -> bool:  # no per-sequence Cs(0) to learn or recognise
        return self.zero_cs0 or self.cs0_encoder or self.cell != "mtrnn"  # a gated cell has no slow context

    @property
    def n(self) -> int:  # neurons with state (IO + Cf + Cs)
        return self.io + self.fast + self.slow


def group_rates(s: Sizes, features: float, joints: float) -> torch.Tensor:
    """(io,) one value per IO unit: `features` on the image features, `joints` on the joints
    (feedback rates, or loss weights)."""
    return torch.tensor([float(features)] * s.features + [float(joints)] * s.joints)


def forward_model(s: Sizes) -> torch.Tensor:
    """The feedback of a forward model: features closed loop (1), joints read from the motion (0)."""
    return group_rates(s, 1.0, 0.0)


def connectivity(s: Sizes) -> torch.Tensor:
    """(n, n) 0/1 mask, rows = receiving neuron, columns = sending neuron."""
    g = torch.tensor([0] * s.io + [1] * s.fast + [2] * s.slow)  # group of each neuron
    return ((g[:, None] - g[None, :]).abs() <= 1).float()  # no IO <-> Cs


class MTRNN(nn.Module):
    """Weights of the body model (W, b) and of the PB nodes (V); per-sequence Cs(0) and PB
    values live outside it, as tensors the training phases own."""

    def __init__(self, sizes: Sizes, generator: torch.Generator | None = None):
        super().__init__()
        self.sizes = s = sizes
        n = s.n
        bound = 1.0 / n**0.5
        rand = lambda *shape: (torch.rand(*shape, generator=generator) * 2 - 1) * bound  # noqa: E731
        self.W = nn.Parameter(rand(n, n))  # (n, n) recurrent weights, masked
        self.b = nn.Parameter(torch.zeros(n))
        self.V = nn.Parameter(torch.zeros(n, s.pb))  # (n, pb) PB weights; zero: PB starts inert
        # (slow, io) first-frame encoder of u_s(0); zero: it starts as zero_cs0
        self.E = nn.Parameter(torch.zeros(s.slow, s.io)) if s.cs0_encoder else None
        # (n, io) weights of the first frame, a constant input; zero: it starts inert, as V
        self.U = nn.Parameter(torch.zeros(n, s.io)) if s.start_input else None
        self.register_buffer("mask", connectivity(s))
        tau = torch.tensor([s.tau_io] * s.io + [s.tau_fast] * s.fast + [s.tau_slow] * s.slow)
        self.register_buffer("inv_tau", 1.0 / tau)

    def body_parameters(self) -> list[nn.Parameter]:
        return [self.W, self.b] + [p for p in (self.E, self.U) if p is not None]

    def begin(self, teacher: torch.Tensor, cs0: torch.Tensor, pb: torch.Tensor) -> tuple[tuple, tuple]:
        """(the state at t = 0: u(0), y(0); what every step reads: the per-sequence constant drive
        (B, n) and the masked W) for `unroll`."""
        s = self.sizes
        B = len(teacher)
        drive = pb @ self.V.T + self.b  # (B, n) constant within a sequence: V pb + b
        if s.start_input:
            drive = drive + teacher[:, 0] @ self.U.T  # ... + U x(0)
        if s.cs0_encoder:
            u0_slow = teacher[:, 0] @ self.E.T  # (B, slow) u_s(0) = E x(0)
        else:
            u0_slow = torch.zeros_like(cs0) if s.zero_cs0 else cs0  # u_s(0) = Cs(0), or 0 (mtrnn.zero_cs0)
        u = torch.cat([teacher.new_zeros(B, s.io + s.fast), u0_slow], dim=1)  # (B, n) u(0)
        return (u, torch.sigmoid(u)), (drive, self.W * self.mask)

    def step(self, x_io: torch.Tensor, state: tuple, const: tuple) -> tuple[tuple, torch.Tensor]:
        """One update from the IO input x_io (B, io): (new state, the IO units' outputs sigma(u_io))."""
        (u, y), (drive, W) = state, const
        x = torch.cat([x_io, y[:, self.sizes.io:]], dim=1)  # (B, n): IO input, context outputs
        u = (1.0 - self.inv_tau) * u + self.inv_tau * (x @ W.T + drive)  # u(t) = (1 - 1/tau) u(t-1) + (1/tau)(W x + V pb + b)
        y = torch.sigmoid(u)  # y(t) = sigma(u(t))
        return (u, y), y[:, : self.sizes.io]

    def forward(self, teacher: torch.Tensor, cs0: torch.Tensor, pb: torch.Tensor, feedback: float | torch.Tensor,
                steps: int | None = None) -> torch.Tensor:
        return unroll(self, teacher, cs0, pb, feedback, steps)


def unroll(model: nn.Module, teacher: torch.Tensor, cs0: torch.Tensor, pb: torch.Tensor,
           feedback: float | torch.Tensor, steps: int | None = None) -> torch.Tensor:
    """teacher (B, T, io), cs0 (B, slow), pb (B, pb), feedback a scalar or (io,) ->
    predictions y_io (B, steps, io) of a body model with `begin` and `step` (the MTRNN, or a
    gated cell, tba/model/gated.py): the IO feedback and the feature units' output forms are
    the same whatever the cell.

    Prediction t is of teacher[:, t + 1]; steps defaults to T - 1. With feedback = 1 on
    every unit only teacher[:, 0] is read (closed loop).
    """
    s = model.sizes
    B, T, io = teacher.shape
    steps = T - 1 if steps is None else steps
    if io != s.io or cs0.shape != (B, s.slow) or pb.shape != (B, s.pb):
        raise ValueError(f"{type(model).__name__} with io {s.io}, slow {s.slow}, pb {s.pb} got teacher "
                         f"{list(teacher.shape)}, cs0 {list(cs0.shape)}, pb {list(pb.shape)}")
    a = torch.as_tensor(feedback, dtype=teacher.dtype, device=teacher.device)  # () or (io,)
    closed = bool((a == 1.0).all())
    if a.ndim > 1 or (a.ndim == 1 and a.shape[0] != io):
        raise ValueError(f"feedback has shape {list(a.shape)}: one rate, or one per IO unit ({io})")
    if not closed and steps > T - 1:
        raise ValueError(f"{steps} steps with feedback {feedback} read teacher frames up to {steps - 1}; "
                         f"the teacher has {T}: only closed loop (feedback 1) runs past the teacher")
    state, const = model.begin(teacher, cs0, pb)
    y_io = teacher[:, 0]  # y_io(-1): the first input is the first teacher frame
    F = s.features
    outputs = []
    for t in range(steps):
        # x_io(t) = (1 - a) teacher(t) + a y_io(t-1); closed loop (a = 1) needs no teacher
        x_io = y_io if closed else (1.0 - a) * teacher[:, t] + a * y_io
        state, y_io = model.step(x_io, state, const)
        if s.residual:  # y_f(t) = x_f(t) + sigma(u_f(t)) - 1/2 on the feature units
            y_io = torch.cat([x_io[:, :F] + y_io[:, :F] - 0.5, y_io[:, F:]], dim=1)
        elif s.displacement:  # y_f(t) = x_f(0) + sigma(u_f(t)) - 1/2
            y_io = torch.cat([teacher[:, 0, :F] + y_io[:, :F] - 0.5, y_io[:, F:]], dim=1)
        outputs.append(y_io)
    return torch.stack(outputs, dim=1)  # (B, steps, io)


def prediction_loss(pred: torch.Tensor, teacher: torch.Tensor, start: int = 0,
                    weights: torch.Tensor | None = None) -> torch.Tensor:
    """Mean squared error of predictions (B, S, io) against teacher[:, 1:S+1], from step `start`,
    each IO unit weighted by `weights` (io,) (default: equally):
        L = sum_{b,t,i} w_i (y_i - teacher_i)^2 / (B S sum_i w_i)  (times io: equal weights give the plain mean)

    The shapes must match exactly: a teacher too short for the predictions would otherwise
    broadcast or silently compare fewer steps."""
    B, S, io = pred.shape
    if teacher.shape[0] != B or teacher.shape[2] != io or teacher.shape[1] < S + 1:
        raise ValueError(f"predictions {list(pred.shape)} need a teacher of shape [{B}, >= {S + 1}, {io}], "
                         f"got {list(teacher.shape)}")
    err = (pred[:, start:] - teacher[:, 1 + start: S + 1]) ** 2  # (B, S - start, io)
    if weights is None:
        return err.mean()
    w = weights.to(err)
    return (err * w).mean() / w.mean()
