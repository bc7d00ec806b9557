"""Hessian-free optimisation: the curvature products and the step logic, on small problems."""

from __future__ import annotations

import numpy as np
import pytest
import torch
from torch.func import hessian, jacrev

from omegaconf import OmegaConf

from tba.config import HFConfig
from tba.features import autoencoder as ae
from tba.features import hessian_free as hf


def settings(**overrides) -> hf.HFSettings:
    """The configured defaults (HFConfig), with overrides."""
    return hf.HFSettings.from_config(OmegaConf.structured(HFConfig), **overrides)

@pytest.fixture(autouse=True)
def _float64():
    torch.set_default_dtype(torch.float64)  # exact comparisons on tiny problems
    yield
    torch.set_default_dtype(torch.float32)


def tiny_net():
    lay = ae.layout(6, [5], 3)
    theta = ae.init_params(lay, "xavier", torch.Generator().manual_seed(0)).double()
    x = torch.rand(7, 6, generator=torch.Generator().manual_seed(1)).double()
    return lay, theta, x


def test_gauss_newton_vector_product_equals_explicit_jt_h_j_v():
    lay, theta, x = tiny_net()
    output = lambda t, xb: ae.logits(t, lay, xb)  # noqa: E731
    v = torch.randn(theta.shape, generator=torch.Generator().manual_seed(2)).double()
    J = jacrev(lambda t: output(t, x).reshape(-1))(theta)  # (B*D, P)
    z = output(theta, x)
    H = hessian(lambda zz: ae.loss_from_logits(zz.reshape(z.shape), x))(z.reshape(-1))  # (B*D, B*D)
    explicit = J.T @ H @ J @ v
    product = hf.gauss_newton_operator(output, ae.loss_from_logits, theta, x)(v)
    assert torch.allclose(product, explicit, rtol=1e-10, atol=1e-12)
    # for the logistic matching loss, H_L is diagonal with p (1 - p) / B
    p = torch.sigmoid(z).reshape(-1)
    assert torch.allclose(torch.diag(H), p * (1 - p) / x.shape[0])


def test_the_autoencoders_squared_gradients_equal_per_case_gradients():
    lay, theta, x = tiny_net()
    generic = hf.mean_squared_gradients(lambda t, xb: ae.logits(t, lay, xb), ae.loss_from_logits, theta, x)
    assert torch.allclose(ae.mean_squared_gradients(theta, lay, x), generic, rtol=1e-9, atol=1e-14)


def _ill_conditioned_least_squares():
    """Linear least squares with condition number 1e4: z = X theta, loss 1/2 |z - y|^2 / B."""
    gen = torch.Generator().manual_seed(3)
    U, _ = torch.linalg.qr(torch.randn(40, 40, generator=gen))
    V, _ = torch.linalg.qr(torch.randn(10, 10, generator=gen))
    X = U[:, :10] @ torch.diag(torch.logspace(0, 2, 10)) @ V.T  # singular values 1 .. 100
    y = torch.randn(40, generator=gen)
    output = lambda t, batch: X @ t  # noqa: E731
    loss = lambda z, batch: 0.5 * ((z - y) ** 2).sum() / len(y)  # noqa: E731
    optimum = float(loss(X @ torch.linalg.lstsq(X, y).solution, None))
    return output, loss, torch.zeros(10), optimum


def test_one_hf_step_beats_the_best_gradient_step_on_an_ill_conditioned_problem():
    output, loss, theta, optimum = _ill_conditioned_least_squares()
    f = lambda t: float(loss(output(t, None), None))  # noqa: E731
    new, info = hf.step(theta, hf.HFState(damping=1e-3), settings(damping=1e-3, max_cg=50, weight_decay=0.0),
                        output, loss, None, None)
    g = torch.func.grad(lambda t: loss(output(t, None), None))(theta)
    best_gradient_step = min(f(theta - lr * g) for lr in np.logspace(-4, 2, 400))
    assert info.accepted
    assert f(new) < best_gradient_step
    # not marginally: HF closes nearly all of the gap to the optimum, a gradient step does not
    assert f(new) - optimum < 0.01 * (f(theta) - optimum)
    assert best_gradient_step - optimum > 0.1 * (f(theta) - optimum)


def test_damping_rises_after_a_rejected_step_and_falls_after_a_good_one():
    output, loss, theta, _ = _ill_conditioned_least_squares()
    s = settings(max_cg=50, weight_decay=0.0)
    # a quadratic objective agrees with its model: rho ~ 1, lambda drops by 2/3
    state = hf.HFState(damping=1.0)
    _, good = hf.step(theta, state, s, output, loss, None, None)
    assert good.accepted and good.rho > 0.75 and state.damping == pytest.approx(1.0 * 2 / 3)
    # a curvature batch that badly underestimates the true curvature: the step overshoots
    fake_output = lambda t, batch: output(t, batch) * (1.0 if batch is None else 0.05)  # noqa: E731
    state = hf.HFState(damping=1e-4)
    new, bad = hf.step(theta, state, s, fake_output, loss, None, "curvature")
    assert not bad.accepted and torch.equal(new, theta)
    assert bad.rho < 0.25 and state.damping == pytest.approx(1e-4 * 1.5)


def test_cg_stops_on_relative_progress_before_its_iteration_cap():
    gen = torch.Generator().manual_seed(4)
    Q, _ = torch.linalg.qr(torch.randn(300, 300, generator=gen))
    A_mat = Q @ torch.diag(torch.logspace(0, 3, 300)) @ Q.T
    b = torch.randn(300, generator=gen)
    saved, iters, stop = hf.conjugate_gradient(lambda v: A_mat @ v, b, torch.zeros(300), torch.ones(300), 1000, 5e-4,
                                               1.3)
    assert 10 < iters < 300 and stop == "progress"
    phis = [phi for _, _, phi in saved]
    assert all(a >= b for a, b in zip(phis, phis[1:]))  # the quadratic falls monotonically
    assert [i for i, _, _ in saved][:4] == [1, 2, 3, 4]  # saved at ceil(1.3 ** j)


def test_backtracking_keeps_an_earlier_cg_iterate_when_later_ones_overshoot():
    # z = sin(X theta): the Gauss-Newton model is linear least squares, whose minimiser lies
    # where the sine has long turned over, so CG's last iterates are worse than earlier ones
    _, _, theta, _ = _ill_conditioned_least_squares()
    # (a draw whose overshoot is wide, CG's iterate 11 of 21 with native or AVX2-held float
    # kernels alike: seed 3 with targets 3 y overshot by one kernel set and not by another)
    gen = torch.Generator().manual_seed(10)
    X = torch.linalg.qr(torch.randn(40, 40, generator=gen))[0][:, :10] @ torch.diag(torch.logspace(0, 2, 10))
    y = 5 * torch.randn(40, generator=gen)
    output = lambda t, batch: torch.sin(X @ t)  # noqa: E731
    loss = lambda z, batch: 0.5 * ((z - y) ** 2).sum() / len(y)  # noqa: E731
    s = settings(max_cg=100, weight_decay=0.0)
    A = hf.gauss_newton_operator(output, loss, theta, None)
    g = torch.func.grad(lambda t: loss(output(t, None), None))(theta)
    saved, _, _ = hf.conjugate_gradient(lambda v: A(v) + 1e-6 * v, -g, torch.zeros(10), torch.ones(10), 100,
                                        s.cg_eps, s.backtrack)
    f = lambda t: float(loss(output(t, None), None))  # noqa: E731
    new, info = hf.step(theta, hf.HFState(damping=1e-6), s, output, loss, None, None)
    assert info.chosen_iteration < info.cg_iterations, "backtracking should have kept an earlier iterate"
    assert info.accepted and f(new) < f(theta + saved[-1][1]) < f(theta)


def test_a_warm_start_that_points_uphill_is_reset_to_zero():
    output, loss, theta, _ = _ill_conditioned_least_squares()
    g = torch.func.grad(lambda t: loss(output(t, None), None))(theta)
    s = settings(max_cg=50, weight_decay=0.0)
    downhill = hf.HFState(damping=1e-3, direction=-1e-3 * g)  # a short step downhill
    _, info = hf.step(theta, downhill, s, output, loss, None, None)
    assert info.warm_started
    uphill = hf.HFState(damping=1e-3, direction=g)  # along the gradient: uphill on the new model
    _, info = hf.step(theta, uphill, s, output, loss, None, None)
    assert not info.warm_started and info.accepted
