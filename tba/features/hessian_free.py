"""Hessian-free optimisation (Martens, ICML 2010), for any model with a flat parameter vector.

One step minimises the damped Gauss-Newton model of the objective around theta,

    q(p) = f(theta) + g^T p + 1/2 p^T (G + lambda I) p,      G = J^T H_L J,

with preconditioned linear conjugate gradient, then adapts lambda Levenberg-Marquardt style.
What Martens (2010) prescribes, each in its own function below:
- G v from one forward-mode (J v) and one reverse-mode (J^T u) product, never a matrix;
- CG stopped by relative progress of q: at iteration i > k = max(10, 0.1 i) stop once
  (q(x_i) - q(x_{i-k})) / q(x_i) < k * eps;
- warm start: CG begins at decay * (the previous step's last CG iterate);
- CG-iterate backtracking: of the iterates saved at i = ceil(gamma^j), take the last one
  before the objective starts rising when walking back from the end;
- diagonal preconditioner M = (diag(mean_i grad f_i ** 2) + lambda) ** alpha;
- lambda *= 3/2 if rho < 1/4, *= 2/3 if rho > 3/4, rho = (f(theta + p) - f(theta)) / (q(p) - f(theta))
  with q the undamped model;
- gradient and curvature on separate mini-batches.
Beyond the 2010 paper, from Martens & Sutskever (2012): CG restarts from zero when the
warm start is uphill, and an Armijo line search shrinks the chosen step until the objective
falls enough; a step that finds no such decrease is rejected (theta unchanged), and then
lambda has risen (its rho is below 1/4).

To use it on another model, supply `output(theta, batch) -> z` and `loss(z, batch) -> scalar`
with the loss convex in z (a "matching loss", e.g. cross-entropy on logits or squared error),
so that G is positive semi-definite.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from typing import Any, Callable, Optional

import torch
from torch.func import grad, grad_and_value, jvp, vjp, vmap

Output = Callable[[torch.Tensor, Any], torch.Tensor]  # (theta (P,), batch) -> z
Loss = Callable[[torch.Tensor, Any], torch.Tensor]  # (z, batch) -> scalar


@dataclass
class HFSettings:
    """The optimiser's constants; their defaults and meaning: HFConfig in tba/config.py."""

    damping: float  # initial lambda
    max_cg: int
    cg_eps: float
    warm_decay: float
    precond_exponent: float
    backtrack: float  # save CG iterates at ceil(backtrack ** j)
    weight_decay: float  # adds weight_decay / 2 * |theta|^2 to the objective
    boost: float
    drop: float
    armijo: float
    line_search_steps: int
    line_search_shrink: float

    @classmethod
    def from_config(cls, hf, **overrides) -> "HFSettings":
        """From an HFConfig (the fields of the same names), with keyword overrides."""
        return cls(**{f.name: overrides.get(f.name, hf[f.name]) for f in fields(cls)})


@dataclass
class HFState:
    damping: float
    direction: Optional[torch.Tensor] = None  # last CG iterate, for the warm start


@dataclass
class StepInfo:
    loss_before: float
    loss_after: float
    rho: float
    damping: float  # lambda after the update
    cg_iterations: int
    chosen_iteration: int
    accepted: bool
    step_size: float  # what the line search kept of the CG step
    cg_stop: str  # why CG stopped: "progress" (Martens' rule), "max_cg" or "curvature" (indefinite)
    warm_started: bool  # CG began from the decayed previous direction (else from zero)


def objective(output: Output, loss: Loss, theta: torch.Tensor, batch, weight_decay: float) -> torch.Tensor:
    f = loss(output(theta, batch), batch)
    return f + 0.5 * weight_decay * theta.dot(theta) if weight_decay else f


def gauss_newton_operator(output: Output, loss: Loss, theta: torch.Tensor, batch) -> Callable:
    """v -> G v = J^T H_L J v at theta on `batch` (the reverse-mode linearisation is reused)."""
    f = lambda t: output(t, batch)  # noqa: E731
    z, pullback = vjp(f, theta)
    dloss = grad(lambda zz: loss(zz, batch))

    def product(v: torch.Tensor) -> torch.Tensor:
        _, Jv = jvp(f, (theta,), (v,))  # J v            (forward mode)
        _, HJv = jvp(dloss, (z,), (Jv,))  # H_L J v        (Hessian of the loss in z)
        return pullback(HJv)[0]  # J^T H_L J v    (reverse mode)

    return product


def mean_squared_gradients(output: Output, loss: Loss, theta: torch.Tensor, cases: torch.Tensor,
                           chunk: int = 32) -> torch.Tensor:
    """diag(mean_i grad f_i ** 2) over the cases (rows of a tensor), by per-case gradients."""

    def case_grad(t, x):
        xb = x.unsqueeze(0)
        return grad(lambda tt: loss(output(tt, xb), xb))(t)

    per_case = vmap(case_grad, in_dims=(None, 0))
    total = torch.zeros_like(theta)
    for s in range(0, len(cases), chunk):
        total += per_case(theta, cases[s:s + chunk]).pow(2).sum(0)
    return total / len(cases)


def conjugate_gradient(A: Callable, b: torch.Tensor, x0: torch.Tensor, precond: torch.Tensor,
                       max_iters: int, eps: float, save_factor: float):
    """Minimise phi(x) = 1/2 x^T A x - b^T x by preconditioned CG from x0.

    Returns (saved, iterations, stop): saved is [(i, x_i, phi(x_i))] at i = ceil(save_factor ** j)
    and at the last iteration; stop says why CG ended ("progress", "max_cg", "curvature").
    """
    x = x0.clone()
    r = b - A(x)
    y = r / precond
    p = y.clone()
    ry = r.dot(y)
    phis: list[float] = []
    saved = []
    next_save, j = 1, 0
    i, stop = 0, "max_cg"
    for i in range(1, max_iters + 1):
        Ap = A(p)
        curvature = p.dot(Ap)
        if curvature <= 0:  # only for an indefinite A; G + lambda I never is
            i -= 1
            stop = "curvature"
            break
        alpha = ry / curvature
        x += alpha * p
        r -= alpha * Ap
        y = r / precond
        ry_next = r.dot(y)
        p = y + (ry_next / ry) * p
        ry = ry_next
        phi = float(-0.5 * x.dot(b + r))  # phi(x) = 1/2 x^T A x - b^T x, with A x = b - r
        phis.append(phi)
        if i == next_save:
            saved.append((i, x.clone(), phi))
            while next_save <= i:
                j += 1
                next_save = math.ceil(save_factor ** j)
        k = max(10, math.ceil(0.1 * i))
        if i > k and phi < 0 and (phi - phis[i - k - 1]) / phi < k * eps:
            stop = "progress"
            break
    if not saved or saved[-1][0] != i:
        saved.append((i, x.clone(), phis[-1] if phis else 0.0))
    return saved, i, stop


def step(theta: torch.Tensor, state: HFState, settings: HFSettings, output: Output, loss: Loss,
         grad_batch, curv_batch, precond_cases: Optional[torch.Tensor] = None,
         squared_gradients: Optional[Callable] = None) -> tuple[torch.Tensor, StepInfo]:
    """One HF iteration. Returns the new theta (the same tensor if the step was rejected).

    `precond_cases` (rows of a tensor) enable the diagonal preconditioner; a model may pass
    its own fast `squared_gradients(theta, cases)`, else per-case gradients are vmapped.
    """
    wd, lam = settings.weight_decay, state.damping
    f = lambda t: objective(output, loss, t, grad_batch, wd)  # noqa: E731
    g, f0 = grad_and_value(f)(theta)
    f0 = float(f0)
    G = gauss_newton_operator(output, loss, theta, curv_batch)
    A = lambda v: G(v) + (lam + wd) * v  # noqa: E731  (G + wd I is the objective's GN matrix)
    if precond_cases is not None:
        sq = squared_gradients or (lambda t, c: mean_squared_gradients(output, loss, t, c))
        diag = sq(theta, precond_cases) + wd
        precond = (diag + lam) ** settings.precond_exponent
    else:
        precond = torch.ones_like(theta)
    warm = state.direction is not None
    x0 = settings.warm_decay * state.direction if warm else torch.zeros_like(theta)
    if warm and float(0.5 * x0.dot(A(x0)) + g.dot(x0)) >= 0:
        x0, warm = torch.zeros_like(theta), False  # the old direction is uphill on the new model: start afresh
    saved, iters, stop = conjugate_gradient(A, -g, x0, precond, settings.max_cg, settings.cg_eps,
                                            settings.backtrack)

    # backtrack over the saved iterates: walk back from the last while the objective falls
    with torch.no_grad():
        best_i, best_p, best_phi = saved[-1]
        best_f = float(f(theta + best_p))
        for i, p, phi in reversed(saved[:-1]):
            fp = float(f(theta + p))
            if fp >= best_f:
                break
            best_i, best_p, best_phi, best_f = i, p, phi, fp
    # rho = actual / predicted reduction, predicted by the undamped model (Martens 2010):
    # q(p) - f = g^T p + 1/2 p^T (G + wd I) p = phi(p) - lambda/2 |p|^2
    predicted = best_phi - 0.5 * lam * float(best_p.dot(best_p))
    rho = (best_f - f0) / predicted if predicted < 0 else -math.inf
    if rho < 0.25:
        lam *= settings.boost
    elif rho > 0.75:
        lam *= settings.drop
    # Armijo backtracking along the chosen step (Martens & Sutskever 2012, section 8.8):
    # sufficient decrease f(theta + a p) <= f(theta) + c a g^T p, else shrink a
    slope = float(g.dot(best_p))
    alpha, f_new = 1.0, best_f
    with torch.no_grad():
        for _ in range(settings.line_search_steps):
            if f_new <= f0 + settings.armijo * alpha * slope:
                break
            alpha *= settings.line_search_shrink
            f_new = float(f(theta + alpha * best_p))
    accepted = slope < 0 and f_new <= f0 + settings.armijo * alpha * slope
    state.damping = lam
    state.direction = saved[-1][1] if accepted else None  # a rejected direction is no warm start
    new_theta = theta + alpha * best_p if accepted else theta
    return new_theta, StepInfo(f0, f_new if accepted else f0, rho, lam, iters, best_i, accepted, alpha, stop, warm)
