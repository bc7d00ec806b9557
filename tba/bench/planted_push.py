"""Does a body recipe learn a push? A synthetic world where the object moves by a known
function of the motion, trained and scored by the body's own code (no simulator, no images).

    python -m tba.bench.planted_push [--recipe "mtrnn=eipl" ...] [--sequences 150] [overrides ...]

The world: three joints in [0, 1] move from a fixed start pose through two random via-poses
(smoothstep legs, as babbling's two via-poses); a planar hand at (0.5 + rho sin a, 0.1 + rho
cos a) with a = 1.2 pi (q1 - 1/2), rho = 0.25 + 0.5 q2, shifted sideways by 0.1 (q3 - 1/2),
pushes a disc (radius 0.2) it overlaps out to its rim, each step. The "image features" are
the disc's position (2 units, as spatial features' object keypoint) and 6 fixed random
logistic maps of the hand and the joints (the arm's appearance); the teacher is those 8
features followed by the joints, as tba/model/teacher.py builds them.

Each recipe (Hydra overrides: an `mtrnn=` option and settings; default: the default, the
paper's and EIPL's), with the overrides common to all after it, trains a body on the training
sequences (tba/model/body_training.py) and is scored as the evaluation's link (b) scores a
forward model: on held-out motions whose disc moved, the joints given, the features closed
loop, Cs(0) recognised from the joints alone, the disc's predicted final position against its
true one, in pixels of a 32-pixel-wide frame, beside "the disc stays where it started".
"""

from __future__ import annotations

import argparse
import time

import numpy as np
import torch

from tba import progress
from tba.model import body_training, fit, recognition
from tba.model.mtrnn import Sizes, forward_model

FEATURES, JOINTS, PX = 8, 3, 32.0  # feature units, joints, pixels per world unit
RADIUS = 0.2


def world(n: int, steps: int, seed: int) -> dict[str, np.ndarray]:
    """n sequences of `steps` frames: teacher (n, steps, FEATURES + JOINTS) float32 and the
    disc's position (n, steps, 2) in world units."""
    rng = np.random.default_rng(seed)
    q0 = np.full(JOINTS, 0.5)
    via = rng.uniform(0.1, 0.9, (n, 2, JOINTS))
    half = steps // 2
    s = lambda k: 3 * k**2 - 2 * k**3  # noqa: E731 smoothstep 0 -> 1
    leg1 = s(np.linspace(0, 1, half))[None, :, None]
    leg2 = s(np.linspace(0, 1, steps - half + 1)[1:])[None, :, None]
    q = np.concatenate([q0 + leg1 * (via[:, :1] - q0), via[:, :1] + leg2 * (via[:, 1:] - via[:, :1])], 1)  # (n, T, J)
    a, rho = 1.2 * np.pi * (q[..., 0] - 0.5), 0.25 + 0.5 * q[..., 1]
    hand = np.stack([0.5 + rho * np.sin(a) + 0.1 * (q[..., 2] - 0.5), 0.1 + rho * np.cos(a)], -1)  # (n, T, 2)
    disc = np.empty_like(hand)
    o = np.stack([rng.uniform(0.35, 0.65, n), rng.uniform(0.45, 0.7, n)], -1)  # (n, 2)
    for t in range(steps):  # the push: a disc the hand overlaps moves out to the hand's rim
        d = o - hand[:, t]
        dist = np.linalg.norm(d, axis=-1, keepdims=True)
        o = np.where(dist < RADIUS, hand[:, t] + d / np.maximum(dist, 1e-9) * RADIUS, o)
        disc[:, t] = o
    arm = np.concatenate([hand, q], -1)  # (n, T, 5)
    mix = np.random.default_rng(12345).normal(0, 2.0, (arm.shape[-1], FEATURES - 2))  # fixed: the same "camera"
    look = 0.1 + 0.8 / (1 + np.exp(-(arm - arm.mean((0, 1))) @ mix))  # (n, T, 6) in [0.1, 0.9]
    feats = np.concatenate([0.1 + 0.8 * np.clip(disc, 0, 1), look], -1)
    return {"teacher": np.concatenate([feats, q], -1).astype(np.float32), "disc": disc}


def score(m, train: dict, held: dict) -> dict[str, float]:
    """Train a body under mtrnn config m on `train`, score its forward model on `held`'s moved discs."""
    sizes = Sizes.of(m, FEATURES, JOINTS)
    x = torch.from_numpy(train["teacher"])
    aside = max(1, int(round(m.validation_fraction * len(x)))) if m.select_every else 0
    start = time.perf_counter()
    disc = torch.from_numpy(train["disc"][aside:]).float()  # (B, T, 2) in frame widths: the object loss's unit
    model, _, _ = body_training.train_body(m, sizes, x[aside:], x[:aside] if aside else None, label="planted push",
                                      object_xy=disc)
    seconds = time.perf_counter() - start
    disc = held["disc"]
    moved = np.linalg.norm(disc[:, -1] - disc[:, 0], axis=-1) * PX >= 2.0  # as a goal must (eval.min_displacement_px)
    xh = torch.from_numpy(held["teacher"][moved])
    r = recognition.from_motion(model, xh, m.recognition_epochs, m.pb_lr, label="planted push: Cs(0)")
    with torch.no_grad():
        final = model(xh, r.cs0, torch.zeros(len(xh), sizes.pb), forward_model(sizes))[:, -1, :2].numpy()
    predicted = (final - 0.1) / 0.8  # the disc's feature units back to world units
    truth = disc[moved]
    err = np.linalg.norm(predicted - truth[:, -1], axis=-1) * PX
    stays = np.linalg.norm(truth[:, 0] - truth[:, -1], axis=-1) * PX
    return {"final_px": float(np.median(err)), "stays_px": float(np.median(stays)),
            "ratio": float(np.median(err) / np.median(stays)), "moved": float(moved.sum()), "seconds": seconds}


def compose(overrides: list[str]):
    from hydra import compose as hydra_compose, initialize_config_dir

    from tba.cli import CONF_DIR
    from tba.schema import register_configs

    register_configs()
    with initialize_config_dir(config_dir=CONF_DIR, version_base="1.3"):
        return hydra_compose("config", overrides=overrides)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--recipe", action="append", help="one recipe's overrides, e.g. 'mtrnn=default mtrnn.zero_cs0=true' "
                                                      "(repeatable; default: mtrnn=default, mtrnn=paper, mtrnn=eipl)")
    ap.add_argument("--sequences", type=int, default=150, help="training sequences (the paper's babbling: 150)")
    ap.add_argument("--steps", type=int, default=20)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--scale", default="quick", help="the scale whose mtrnn epochs train (quick: 1,500; paper: 20,000)")
    ap.add_argument("overrides", nargs="*", help="Hydra overrides applied to every recipe (mtrnn.body_epochs=...)")
    args = ap.parse_args()
    train, held = world(args.sequences, args.steps, args.seed), world(100, args.steps, args.seed + 1000)
    print(f"planted push: {args.sequences} training motions, 100 held out (seed {args.seed}), {args.steps} steps; "
          f"disc moved >= 2 px in {np.mean(np.linalg.norm(held['disc'][:, -1] - held['disc'][:, 0], axis=-1) * PX >= 2):.0%}")
    print(f"{'final px':>9s} {'stays px':>9s} {'ratio':>6s} {'train s':>8s}  recipe")
    for recipe in args.recipe or ["mtrnn=default", "mtrnn=paper", "mtrnn=eipl"]:
        cfg = compose([*recipe.split(), f"scale={args.scale}", f"seed={args.seed}", *args.overrides])
        with fit.showing(progress.epochs):  # the recipe's training, as a stage shows it
            r = score(cfg.mtrnn, train, held)
        print(f"{r['final_px']:9.2f} {r['stays_px']:9.2f} {r['ratio']:6.2f} {r['seconds']:8.0f}  {recipe}")


if __name__ == "__main__":
    main()
