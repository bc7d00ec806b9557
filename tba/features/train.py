"""Training loops for the feature extractors: the autoencoder with HF or Adam, the spatial
autoencoder with Adam, and the SOM; which images an extractor learns from (`split`), and the
extractor of cfg.features fitted on them (`extractor`).

Each returns the trained parameters and a learning curve, a list of rows
{step, epochs, seconds, train_loss, heldout_mse}. `epochs` counts training images that went
through the network (gradient and curvature mini-batches alike) divided by the training set
size, so HF and Adam are compared on the same footing as well as on wall-clock time.
"""

from __future__ import annotations

import json
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Optional

import numpy as np
import torch

from tba import artifacts, cache, progress
from tba.config import ConfigError, Kind
from tba.features import autoencoder, hessian_free, som, spatial
from tba.features import extractor as fx
from tba.sim.dataset import partition

Report = Callable[[dict], None]


def _eval_rows(x: torch.Tensor, limit: int, generator: torch.Generator) -> torch.Tensor:
    return x if len(x) <= limit else x[torch.randperm(len(x), generator=generator)[:limit]]


def device() -> torch.device:
    """Where the autoencoder trains: a CUDA GPU when there is one, else the CPU."""
    return torch.device("cuda" if torch.cuda.is_available() else "cpu")


CG_STOPS = ("progress", "max_cg", "curvature")  # why CG ended, as logged (curve column cg_stop: index)


def train_dnn(fc, train_x: torch.Tensor, heldout_x: torch.Tensor, report: Optional[Report] = None):
    """fc: the `features` config. Returns (theta (on the CPU), layout, curve).

    Stops after fc.hf.iterations HF iterations (fc.adam.epochs Adam epochs) or, when
    fc.time_budget_s > 0, once that many seconds have passed, whichever comes first."""
    gen = torch.Generator().manual_seed(fc.seed)
    lay = autoencoder.layout(train_x.shape[1], list(fc.hidden), fc.n_features)
    dev = device()
    theta = autoencoder.init_params(lay, fc.init, gen).to(dev)
    train_x = train_x.to(dev)
    probe_x = _eval_rows(heldout_x, 2000, gen).to(dev)
    n, linear = len(train_x), fc.linear_code
    output = lambda t, xb: autoencoder.logits(t, lay, xb, linear)  # noqa: E731
    loss = autoencoder.loss_from_logits
    curve: list[dict] = []
    start = time.perf_counter()
    epochs = 0.0
    budget = fc.hf.iterations if fc.optimizer == "hf" else fc.adam.epochs
    bar = progress.bar(budget, f"features dnn/{fc.optimizer.value}",
                       unit="iteration" if fc.optimizer == "hf" else "epoch")

    def record(step: int, train_loss: float, **extra) -> None:
        row = {"step": step, "epochs": epochs, "seconds": time.perf_counter() - start, "train_loss": train_loss,
               "heldout_mse": autoencoder.recon_mse(theta, lay, probe_x, linear), **extra}
        curve.append(row)
        bar.update(step - bar.n)
        bar.set_postfix(heldout_mse=f"{row['heldout_mse']:.5f}")
        if report:
            report(row)

    def out_of_time() -> bool:
        return fc.time_budget_s > 0 and time.perf_counter() - start > fc.time_budget_s

    if fc.optimizer == "hf":
        h = fc.hf
        settings = hessian_free.HFSettings.from_config(h)
        state = hessian_free.HFState(damping=h.damping)
        squared = lambda t, c: autoencoder.mean_squared_gradients(t, lay, c, linear)  # noqa: E731
        for it in range(1, budget + 1):
            g_idx = torch.randperm(n, generator=gen)[: h.grad_batch] if 0 < h.grad_batch < n else torch.arange(n)
            # the curvature batch is a subset of the gradient batch (Martens & Sutskever 2012)
            c_idx = g_idx[torch.randperm(len(g_idx), generator=gen)[: min(h.curv_batch, len(g_idx))]]
            g_idx, c_idx = g_idx.to(dev), c_idx.to(dev)
            curv = train_x[c_idx]
            precond = curv[: h.precond_cases] if h.precond_cases > 0 else None
            theta, info = hessian_free.step(theta, state, settings, output, loss, train_x[g_idx], curv, precond,
                                            squared)
            epochs += (len(g_idx) + info.cg_iterations * len(c_idx)) / n
            if it % fc.eval_every == 0 or it == budget or out_of_time():
                record(it, info.loss_after, damping=info.damping, rho=info.rho, cg_iterations=info.cg_iterations,
                       cg_stop=CG_STOPS.index(info.cg_stop), accepted=float(info.accepted),
                       warm_started=float(info.warm_started))
            if out_of_time():
                break
    elif fc.optimizer == "adam":
        a = fc.adam
        layers = [(W.clone().requires_grad_(True), b.clone().requires_grad_(True))
                  for W, b in autoencoder.unflatten(theta, lay)]
        # foreach: one kernel per step for all tensors, the same numbers as the flat vector's
        opt = torch.optim.Adam([p for pair in layers for p in pair], lr=a.lr, weight_decay=a.weight_decay,
                               foreach=True)
        for ep in range(1, budget + 1):
            total, seen = 0.0, 0
            for b in torch.randperm(n, generator=gen).split(a.batch):
                xb = train_x[b.to(dev)]
                opt.zero_grad(set_to_none=True)
                value = autoencoder.loss(layers, lay, xb, linear, a.object_weight)
                value.backward()
                opt.step()
                total += value.item() * len(b)
                seen += len(b)
                epochs += len(b) / n
                if out_of_time():
                    break
            if ep % fc.eval_every == 0 or ep == budget or out_of_time():
                theta = autoencoder.flatten(layers).detach()
                record(ep, total / seen)
            if out_of_time():
                break
        theta = autoencoder.flatten(layers).detach()
    else:
        raise ValueError(f"features.optimizer must be 'hf' or 'adam', got {fc.optimizer!r}")
    bar.close()
    return theta.cpu(), lay, curve


def train_spatial(fc, train_x: torch.Tensor, heldout_x: torch.Tensor, image_shape, report: Optional[Report] = None):
    """Adam on the spatial autoencoder's cross-entropy. Returns (flat parameters (CPU), arch, curve)."""
    gen = torch.Generator().manual_seed(fc.seed)
    s = fc.spatial  # features.n_features = 2 * s.keypoints: checked by tba.validate.check_features
    a = spatial.arch(s.keypoints, list(s.channels), s.sigma_px, image_shape)
    dev = device()
    with torch.random.fork_rng(devices=[]):  # the initial weights from the seed, torch's global generator left as it was
        torch.manual_seed(fc.seed)
        net = spatial.build(a).to(dev).train()
    train_x = train_x.to(dev)
    probe_x = _eval_rows(heldout_x, 2000, gen).to(dev)
    opt = torch.optim.Adam(net.parameters(), lr=s.lr)
    n, curve, epochs, start = len(train_x), [], 0.0, time.perf_counter()
    bar = progress.bar(s.epochs, "features spatial/adam", unit="epoch")
    out_of_time = lambda: fc.time_budget_s > 0 and time.perf_counter() - start > fc.time_budget_s  # noqa: E731
    for ep in range(1, s.epochs + 1):
        total = 0.0
        for b in torch.randperm(n, generator=gen).split(s.batch):
            xb = train_x[b.to(dev)]
            value = autoencoder.loss_from_logits(net(xb), xb, s.object_weight)
            opt.zero_grad(set_to_none=True)
            value.backward()
            opt.step()
            total += value.item() * len(b)
            epochs += len(b) / n
            if out_of_time():
                break
        if ep % fc.eval_every == 0 or ep == s.epochs or out_of_time():
            with torch.no_grad():
                mse = float(((torch.sigmoid(net(probe_x)) - probe_x) ** 2).mean())
            row = {"step": ep, "epochs": epochs, "seconds": time.perf_counter() - start, "train_loss": total / n,
                   "heldout_mse": mse}
            curve.append(row)
            bar.update(ep - bar.n)
            bar.set_postfix(heldout_mse=f"{mse:.5f}")
            if report:
                report(row)
        if out_of_time():
            break
    bar.close()
    return spatial.flat(net), a, curve


def train_som(fc, train_x: torch.Tensor, heldout_x: torch.Tensor, report: Optional[Report] = None):
    """Returns (weights (K, D), tau, curve)."""
    gen = torch.Generator().manual_seed(fc.seed)
    start = time.perf_counter()
    s = fc.som
    w, tau = som.train(train_x, s.rows, s.cols, s.iterations, s.sigma_start, s.sigma_end, gen)
    probe_x = _eval_rows(heldout_x, 2000, gen)
    mse = float(((som.reconstruct(probe_x, w, tau) - probe_x) ** 2).mean())
    row = {"step": s.iterations, "epochs": float(s.iterations), "seconds": time.perf_counter() - start,
           "train_loss": float(((som.reconstruct(train_x[:2000], w, tau) - train_x[:2000]) ** 2).mean()),
           "heldout_mse": mse}
    if report:
        report(row)
    return w, tau, [row]


def tools(cfg) -> tuple[list[str], list[str]]:
    """(trained tools, evaluated-only tools) in the order the config gives them."""
    trained = list(cfg.features.tools)
    return trained, [t for t in cfg.features.eval_tools if t not in trained]


def split(cfg, arrays: dict) -> tuple[dict, dict]:
    """(train, held-out) sequence indices per tool of `arrays` (tool -> babbling arrays): the one
    split for trained tools, every sequence held out for the unseen ones. Features learn from
    all babbling (no selection)."""
    trained, unseen = tools(cfg)
    train_seqs, heldout = {}, {}
    for t in trained:
        train_seqs[t], heldout[t] = partition(arrays[t], cfg.split)
    for t in unseen:
        heldout[t] = np.arange(arrays[t]["joints"].shape[0])
    return train_seqs, heldout


def extractor(cfg, train_x: torch.Tensor, held_x: torch.Tensor) -> tuple[fx.Extractor, list[dict]]:
    """The extractor cfg.features asks for (DNN, spatial autoencoder or SOM), trained on the
    images train_x (N, 1, H, W), scored on held_x, and its learning curve."""
    f = cfg.features
    shape = (cfg.scene.camera.height, cfg.scene.camera.width)
    if f.kind == Kind.som and len(train_x) < f.som.rows * f.som.cols:
        raise ConfigError(f"a {f.som.rows}x{f.som.cols} SOM needs at least {f.som.rows * f.som.cols} training "
                          f"images, the training sequences hold {len(train_x)}: babble more "
                          f"(babble.sequences_per_pose) or shrink features.som.rows/cols")
    if f.kind == Kind.dnn:
        theta, lay, curve = train_dnn(f, train_x, held_x)
        return fx.fit("dnn", theta, lay, 0.0, shape, train_x, f.linear_code), curve
    if f.kind == Kind.spatial:
        params, arch, curve = train_spatial(f, train_x, held_x, shape)
        return fx.fit("spatial", params, [], 0.0, shape, train_x, arch=arch), curve
    w, tau, curve = train_som(f, train_x, held_x)
    return fx.fit("som", w, [], tau, shape, train_x), curve


@dataclass
class FeaturesResult:
    """The features stage's result: the extractor and the babbling it was made and scored on."""
    extractor: fx.Extractor
    path: Path  # the extractor file
    cache_key: str  # the extractor's key: what downstream results depend on
    cache_hit: bool
    run_id: Optional[str]
    metrics: dict
    data: dict  # tool -> BabbleResult, trained and evaluated tools
    curve: list = field(default_factory=list)  # the extractor's learning curve

    @property
    def arrays(self) -> dict:
        """tool -> its babbling arrays."""
        return {t: r.arrays for t, r in self.data.items()}


def cached_extractor(cfg, entry: Path, data: dict, train_seqs: dict, heldout: dict) -> fx.Extractor:
    """The trained extractor: from its cache entry (extractor.npz, curve.json), or trained on
    data (tool -> BabbleResult) into it, locked while it trains."""
    path = entry / "extractor.npz"
    with cache.lock(entry):
        if path.exists():
            return fx.load(path)
        artifacts.remove_stale_temporaries(entry)
        shape = (cfg.scene.camera.height, cfg.scene.camera.width)
        to_x = lambda t, s: fx.as_pixels(data[t].arrays["images"][s], shape)  # noqa: E731
        trained = list(train_seqs)
        ex, curve = extractor(cfg, torch.cat([to_x(t, train_seqs[t]) for t in trained]),
                                    torch.cat([to_x(t, heldout[t]) for t in trained]))
        artifacts.write_text(entry / "curve.json", json.dumps(curve))
        fx.save(path, ex)
        return ex
