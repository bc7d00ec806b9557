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
