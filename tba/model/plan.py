"""Planning a motion from a goal image: recognition through a closed-loop rollout.

Every weight (W, b, V) stays fixed. Per goal g, the initial slow context Cs(0) and the PB
are optimised by BPTT so that the closed-loop rollout (feedback 1) from the start frame
x(0) = (features, joints) of the goal episode predicts the goal's image features at the end:

    min_{cs0, pb}  1/k sum_{t = T-k}^{T-1} | y_feat(t; cs0, pb, x(0)) - goal_feat |^2

(k = `loss_steps`; k = 1 is the final step only), plus, with a `prior`, a penalty that keeps
the search where the model was trained (GLean's lesson: free search finds latent values only
the model believes reach the goal):

    + w 1/D sum_d ((z_d - mu_d) / sd_d)^2,   z = (cs0, pb), mu and sd over the training values

K restarts per goal run as one batch of B x K rows, each from its own starting point; the
restart with the lowest goal loss is kept (as GLean does). The planned joints are the joint
part of that rollout.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np
import torch

from tba.model.fit import only_training
from tba.model.mtrnn import MTRNN, forward_model


@dataclass
class Prior:
    """Where training left Cs(0) and PB: per-dimension mean and spread, and the penalty's weight."""

    cs0_mean: torch.Tensor  # (slow,)
    cs0_sd: torch.Tensor  # (slow,)
    pb_mean: torch.Tensor  # (pb,)
    pb_sd: torch.Tensor  # (pb,)
    weight: float

    @classmethod
    def of(cls, cs0: torch.Tensor, pb: torch.Tensor, weight: float, floor: float = 1e-3) -> "Prior":
        """From training values cs0 (M, slow) and pb (N, pb); sd floored so an unused PB unit is not infinitely held."""
        sd = lambda v: v.std(0).clamp_min(floor) if len(v) > 1 else torch.ones(v.shape[1])  # noqa: E731
        return cls(cs0.mean(0), sd(cs0), pb.mean(0), sd(pb), weight)

    def penalty(self, cs0: torch.Tensor, pb: torch.Tensor) -> torch.Tensor:
        """(R,) w mean_d ((z_d - mu_d) / sd_d)^2 over the Cs(0) and PB dimensions of each row."""
        z = torch.cat([(cs0 - self.cs0_mean.to(cs0)) / self.cs0_sd.to(cs0), (pb - self.pb_mean.to(pb)) / self.pb_sd.to(pb)], 1)
        return self.weight * (z ** 2).mean(1)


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
         optimise: tuple[str, ...] = ("cs0", "pb"), prior: Prior | None = None) -> Planned:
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
                loss = goal_loss(model(first, cs0, pb, 1.0, steps), goals, loss_steps)
                (loss if prior is None else loss + prior.penalty(cs0, pb)).sum().backward()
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
    """What the model predicts a given motion does: the model run as a forward model, the
    features closed loop and the joints read from the motion (random shooting's predictor):
        x_io(t) = [y_feat(t-1), q(t)]

    start (C, io) the first frame; joints (C, T, J) the motion's normalised joint samples,
    joints[:, 0] the start's; cs0 (C, slow), pb (C, pb). Returns (C, T - 1, io)."""
    C, T, J = joints.shape
    F = model.sizes.io - J
    teacher = torch.cat([start[:, None, :F].expand(C, T, F), joints], dim=-1)  # (C, T, io): only frame 0's features are read
    return model(teacher, cs0, pb, forward_model(model.sizes))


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


def cem(model: MTRNN, start: torch.Tensor, goal: torch.Tensor, motions: Callable[[np.ndarray], np.ndarray],
        low: np.ndarray, high: np.ndarray, cs0: torch.Tensor, pb: torch.Tensor, candidates: int, iterations: int,
        elite: int, rng: np.random.Generator, loss_steps: int = 1) -> tuple[np.ndarray, np.ndarray, int]:
    """Planning over the motion itself: the cross-entropy method over the babbling family's
    parameters (its via-poses), each candidate's outcome predicted by the forward model
    (`follow`). Iteration 1 draws uniformly in the box [low, high] (random shooting); each
    next one draws from a Gaussian fitted to the `elite` best so far, clipped to the box, so
    the search never leaves the motions babbling made. The best candidate seen is kept.

    start (B, io), goal (B, F), cs0 (B, slow), pb (B, pb); low/high (P, J) the box of the
    via-poses; motions(poses (R, P, J)) -> normalised joint samples (R, T, J).
    Returns (best poses (B, P, J), their loss (B,), rollout-steps per goal)."""
    B = start.shape[0]
    P, J = low.shape
    best = np.zeros((B, P, J))
    best_loss = np.full(B, np.inf)
    pool_x, pool_l = np.zeros((B, 0, P, J)), np.zeros((B, 0))
    mean, sd = None, None
    rows = torch.arange(B, device=start.device).repeat_interleave(candidates)  # (B N,) goal of each candidate
    for it in range(iterations):
        if it == 0:
            x = rng.uniform(low, high, size=(B, candidates, P, J))
        else:
            x = np.clip(mean[:, None] + sd[:, None] * rng.standard_normal((B, candidates, P, J)), low, high)
        q = torch.from_numpy(motions(x.reshape(B * candidates, P, J))).to(start)  # (B N, T, J)
        with torch.no_grad():
            loss = goal_loss(follow(model, start[rows], q, cs0[rows], pb[rows]), goal[rows], loss_steps)
        loss = loss.reshape(B, candidates).cpu().numpy()
        pool_x, pool_l = np.concatenate([pool_x, x], 1), np.concatenate([pool_l, loss], 1)
        order = np.argsort(pool_l, axis=1)[:, :elite]  # (B, E) the elite so far
        pool_x, pool_l = np.take_along_axis(pool_x, order[..., None, None], 1), np.take_along_axis(pool_l, order, 1)
        mean, sd = pool_x.mean(1), pool_x.std(1) + 1e-3 * (high - low)  # (B, P, J)
        better = pool_l[:, 0] < best_loss
        best[better], best_loss[better] = pool_x[better, 0], pool_l[better, 0]
    return best, best_loss, iterations * candidates * (q.shape[1] - 1)  # B N (T - 1) forward steps per iteration


def plan_from_prefix(model: MTRNN, start: torch.Tensor, goal: torch.Tensor, observed: torch.Tensor, steps: int,
                     iterations: int, lr: float, cs0: torch.Tensor, pb: torch.Tensor, loss_steps: int = 1,
                     prior: Prior | None = None) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor, torch.Tensor]:
    """Re-planning once frames 0..s of the motion have been seen: Cs(0) and PB by BPTT so that
    the closed-loop rollout from x(0) reproduces the observed frames and ends at the goal:

        min  1/(s io) sum_{t=1}^{s} |y(t) - x_obs(t)|^2 + 1/k sum_{t=T-k}^{T-1} |y_feat(t) - goal|^2  (+ prior)

    so the context the rest of the motion is generated from agrees with what the world did.
    start (B, io), goal (B, F), observed (B, s + 1, io) frames 0..s, cs0 (B, slow) and pb
    (B, pb) where to start from. Returns (prediction (B, steps, io), cs0, pb, goal loss (B,))."""
    s = observed.shape[1] - 1
    if not 1 <= s < steps:
        raise ValueError(f"{s} observed frames after the start: re-planning needs 1 .. {steps - 1}")
    like = dict(device=start.device, dtype=start.dtype)
    cs0, pb = cs0.to(**like).clone(), pb.to(**like).clone()
    first, seen, goal = start[:, None, :], observed[:, 1:].to(**like), goal.to(**like)
    opt = torch.optim.Adam([cs0, pb], lr=lr)
    with only_training(model, [cs0, pb]):
        for _ in range(iterations):
            opt.zero_grad(set_to_none=True)
            pred = model(first, cs0, pb, 1.0, steps)  # (B, steps, io)
            loss = ((pred[:, :s] - seen) ** 2).mean(dim=(1, 2)) + goal_loss(pred, goal, loss_steps)
            (loss if prior is None else loss + prior.penalty(cs0, pb)).sum().backward()
            opt.step()
    with torch.no_grad():
        cs0, pb = cs0.detach(), pb.detach()
        pred = model(first, cs0, pb, 1.0, steps)
    return pred, cs0, pb, goal_loss(pred, goal, loss_steps)
