"""Planning a motion from a goal image: recognition through a closed-loop rollout.

Every weight (W, b, V) stays fixed. Per goal g, the initial slow context Cs(0) and the PB
are optimised by BPTT so that the closed-loop rollout (feedback 1) from the start frame
x(0) = (features, joints) of the goal episode predicts the goal's image features at the end:

    min_{cs0, pb}  1/k sum_{t = T-k}^{T-1} | y_feat(t; cs0, pb, x(0)) - goal_feat |^2

(k = `loss_steps`; k = 1 is the final step only). K restarts per goal run as one batch of
B x K rows, each from its own starting point; the restart with the lowest loss is kept
(as GLean does). The planned joints are the joint part of that rollout.
"""

from __future__ import annotations

from dataclasses import dataclass
import torch

from tba.model.fit import only_training
from tba.model.mtrnn import MTRNN


@dataclass
class Planned:
    cs0: torch.Tensor  # (B, slow) of the best restart per goal
    pb: torch.Tensor  # (B, pb)
    prediction: torch.Tensor  # (B, steps, io) its closed-loop rollout, predictions 1 .. steps
    loss: torch.Tensor  # (B,) its planning loss
    restart: torch.Tensor  # (B,) which restart it was
    rollout_steps: int  # model time steps per goal, forward plus backward, all restarts and iterations


def goal_loss(prediction: torch.Tensor, goal: torch.Tensor, loss_steps: int) -> torch.Tensor:
    """(R,) mean squared error of the last `loss_steps` predicted feature vectors against the
    goal features; prediction (R, steps, io), goal (R, F) with F <= io (features first)."""
    f = goal.shape[-1]
    return ((prediction[:, -loss_steps:, :f] - goal[:, None, :]) ** 2).mean(dim=(1, 2))


def plan(model: MTRNN, start: torch.Tensor, goal: torch.Tensor, steps: int, iterations: int, lr: float,
         cs0_init: torch.Tensor, pb_init: torch.Tensor, loss_steps: int = 1,
         optimise: tuple[str, ...] = ("cs0", "pb")) -> Planned:
    """Plan B goals with K restarts each.

    start (B, io) the first frame; goal (B, F) goal features; cs0_init (K, B, slow) and
    pb_init (K, B, pb) the restarts' starting points; `optimise` names what BPTT changes
    (the rest stays at its starting point); steps = predictions per rollout (T - 1)."""
    s = model.sizes
    B, K = start.shape[0], cs0_init.shape[0]
    if start.shape != (B, s.io):
        raise ValueError(f"start frames have shape {tuple(start.shape)}, expected ({B}, {s.io})")
    if goal.ndim != 2 or goal.shape[0] != B or goal.shape[1] > s.io:
        raise ValueError(f"goal features have shape {tuple(goal.shape)}, expected ({B}, <= {s.io})")
    if cs0_init.shape != (K, B, s.slow) or pb_init.shape != (K, B, s.pb):
        raise ValueError(f"restarts: cs0 {tuple(cs0_init.shape)} and pb {tuple(pb_init.shape)}, expected "
                         f"({K}, {B}, {s.slow}) and ({K}, {B}, {s.pb})")
    if not (torch.isfinite(start).all() and torch.isfinite(goal).all()):
        raise ValueError("a start frame or goal holds NaN or infinite values: check the goal image and the extractor")
    if not 1 <= loss_steps <= steps:
        raise ValueError(f"loss_steps={loss_steps} must lie in 1 .. steps={steps}")
    unknown = set(optimise) - {"cs0", "pb"}
    if unknown:
        raise ValueError(f"can optimise cs0 and pb, not {sorted(unknown)}")
    like = dict(device=start.device, dtype=start.dtype)
    cs0 = cs0_init.reshape(K * B, s.slow).to(**like).clone()  # (K B, slow), restart-major
    pb = pb_init.reshape(K * B, s.pb).to(**like).clone()  # (K B, pb)
    first = start.repeat(K, 1)[:, None, :]  # (K B, 1, io): closed loop reads only frame 0
    goals = goal.to(**like).repeat(K, 1)  # (K B, F)
    train = [t for name, t in (("cs0", cs0), ("pb", pb)) if name in optimise]
    if train and iterations > 0:
        opt = torch.optim.Adam(train, lr=lr)
        with only_training(model, train):
            for _ in range(iterations):
                opt.zero_grad(set_to_none=True)
                # rows are independent: the sum's gradient is each row's own
                goal_loss(model(first, cs0, pb, 1.0, steps), goals, loss_steps).sum().backward()
                opt.step()
    with torch.no_grad():
        cs0, pb = cs0.detach(), pb.detach()
        prediction = model(first, cs0, pb, 1.0, steps)  # (K B, steps, io)
        loss = goal_loss(prediction, goals, loss_steps).reshape(K, B)
    best = loss.argmin(0)  # (B,)
    rows = best * B + torch.arange(B, device=best.device)
    per_goal = K * steps * (2 * iterations * bool(train) + 1)  # BPTT: forward + backward, then one forward
    return Planned(cs0[rows], pb[rows], prediction[rows], loss[best, torch.arange(B)], best, per_goal)


def follow(model: MTRNN, start: torch.Tensor, joints: torch.Tensor, cs0: torch.Tensor,
           pb: torch.Tensor) -> torch.Tensor:
    """What the model predicts a given motion does: the features run closed loop while the
    joints are read from the motion (random shooting's predictor).

    start (C, io) the first frame; joints (C, T, J) the motion's normalised joint samples,
    joints[:, 0] the start's; cs0 (C, slow), pb (C, pb). Returns (C, T - 1, io), the MTRNN
    step of tba/model/mtrnn.py with feedback 1 on the F feature units and 0 on the joints:
        x_io(t) = [y_feat(t-1), q(t)]
    """
    s = model.sizes
    C, T, J = joints.shape
    F = s.io - J
    W = model.W * model.mask  # (n, n)
    drive = pb @ model.V.T + model.b  # (C, n)
    u = torch.cat([start.new_zeros(C, s.io + s.fast), cs0], dim=1)  # (C, n) u(0)
    y = torch.sigmoid(u)
    feat = start[:, :F]  # y_feat(-1): the start frame's features
    keep, inv_tau = 1.0 - model.inv_tau, model.inv_tau
    outputs = []
    for t in range(T - 1):
        x = torch.cat([feat, joints[:, t], y[:, s.io:]], dim=1)  # (C, n)
        u = keep * u + inv_tau * (x @ W.T + drive)  # u(t) = (1 - 1/tau) u(t-1) + (1/tau)(W x + V pb + b)
        y = torch.sigmoid(u)
        feat = y[:, :F]
        outputs.append(y[:, : s.io])
    return torch.stack(outputs, dim=1)  # (C, T - 1, io)


def shoot(model: MTRNN, start: torch.Tensor, goal: torch.Tensor, candidates: torch.Tensor, cs0: torch.Tensor,
          pb: torch.Tensor, loss_steps: int = 1, chunk: int = 8192) -> tuple[torch.Tensor, torch.Tensor]:
    """Random shooting with the learned model: of N candidate motions per goal, the one whose
    predicted final features (`follow`) come closest to the goal's.

    start (B, io), goal (B, F), candidates (B, N, T, J) normalised joints, cs0 (B, slow), pb
    (B, pb). Returns (index (B,) of the best candidate, its loss (B,)); B N (T - 1) rollout steps."""
    B, N, T, J = candidates.shape
    rows = torch.arange(B, device=start.device).repeat_interleave(N)  # (B N,) goal of each candidate
    flat = candidates.reshape(B * N, T, J)
    losses = []
    with torch.no_grad():
        for s in range(0, B * N, chunk):
            r = rows[s:s + chunk]
            losses.append(goal_loss(follow(model, start[r], flat[s:s + chunk], cs0[r], pb[r]), goal[r], loss_steps))
    loss = torch.cat(losses).reshape(B, N)
    best = loss.argmin(1)  # (B,)
    return best, loss[torch.arange(B), best]
