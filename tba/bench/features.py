"""Feature extractor comparison: DNN vs SOM vs the spatial autoencoder, and Hessian-free vs Adam, on the same images.

    python -m tba.bench.features                   # paper scale, its HF iterations and Adam epochs
    python -m tba.bench.features --budget-s 300    # 300 s per DNN optimiser instead
    python -m tba.bench.features --scale quick

Runs the real `features` stage (so every variant is also an MLflow run, and cached) for
DNN/HF, DNN/Adam (same network, initialisation and data; the paper scale's budgets, 220 HF
iterations and 130 Adam epochs, take about equal time on 2 cores), SOMs of two sizes
(5x5 and 8x8) and the spatial autoencoder (beyond the paper), then prints
1. per tool, held-out reconstruction MSE and the linear probe's object-position error (px);
2. HF vs Adam: held-out MSE against wall-clock time and epochs, Adam's best, and when (if
   ever) HF reached it;
3. the tool-identity and moved-object probes beside their baselines;
4. feature-extraction speed (images/s) and HF's seconds per iteration.
"""

from __future__ import annotations

import argparse
import json

import pandas as pd

import tba  # noqa: F401
from tba import pipeline
from tba.bench.babble import compose

TOOLS = ["bare", "I", "T", "L", "J", "Y", "C"]


def variants(budget: float) -> dict[str, list[str]]:
    # budget 0: the scale's own iteration and epoch budgets (about equal time at paper scale)
    dnn = [f"features.time_budget_s={budget}", "features.hf.iterations=100000",
           "features.adam.epochs=100000"] if budget > 0 else []
    return {
        "DNN / HF": ["features=dnn", "features.optimizer=hf", *dnn],
        "DNN / Adam": ["features=dnn", "features.optimizer=adam", *dnn],
        "SOM 5x5": ["features=som"],
        "SOM 8x8": ["features=som", "features.som.rows=8", "features.som.cols=8", "features.n_features=64"],
        "spatial": ["features=spatial"],
    }


def what_features_keep(m: dict) -> dict:
    """The tool-identity and moved-object probes of one extractor, with their baselines."""
    return {
        "tool bare/I/T": m["features.tool_id_accuracy.trained"],
        "linear": m["features.tool_id_linear_accuracy.trained"],
        "brightness": m["features.tool_id_brightness_accuracy.trained"],
        "chance": m["features.tool_id_chance.trained"],
        "tool all 7": m["features.tool_id_accuracy.all"],
        "brightness 7": m["features.tool_id_brightness_accuracy.all"],
        "moved obj px": m["features.moved_object_error_px.heldout"],
        "its start px": m["features.moved_object_start_px.heldout"],
        "ratio": m["features.moved_object_vs_start"],
    }


def time_to_reach(curve: list[dict], target: float) -> float | None:
    for row in curve:
        if row["heldout_mse"] <= target:
            return row["seconds"]
    return None


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--scale", default="paper", help="tiny | quick | paper")
    ap.add_argument("--budget-s", type=float, default=0.0,
                    help="wall-clock training budget per DNN optimiser (0: the scale's iteration/epoch budgets)")
    args = ap.parse_args()

    results, curves = {}, {}
    for name, overrides in variants(args.budget_s).items():
        cfg = compose("T", [f"scale={args.scale}", "stage=features", *overrides])
        print(f"== {name}", flush=True)
        r = pipeline.run("features", cfg, quiet=True)
        results[name] = r.metrics
        curves[name] = json.loads((r.path.parent / "curve.json").read_text())
        print(f"   MLflow run {r.run_id}{' (cache hit)' if r.cache_hit else ''}", flush=True)

    rows = []
    for name, m in results.items():
        for t in TOOLS:
            rows.append({"extractor": name, "tool": t, "trained": t in ("bare", "I", "T"),
                         "recon_mse": m[f"features.recon_mse.{t}"],
                         "object_px_error": m[f"features.object_pos_error_px.{t}"]})
    table = pd.DataFrame(rows)
    pd.set_option("display.width", 160)
    print("\nHeld-out reconstruction MSE (pixels in [0, 1]) per tool:")
    print(table.pivot(index="extractor", columns="tool", values="recon_mse")[TOOLS].to_string(float_format="%.5f"))
    print("\nObject-position linear probe error (px, held-out images) per tool:")
    print(table.pivot(index="extractor", columns="tool", values="object_px_error")[TOOLS].to_string(float_format="%.2f"))
    print("\nWhat one held-out frame's features tell (each beside its trivial answer):")
    print(pd.DataFrame([what_features_keep(m) for m in results.values()], index=list(results)).to_string(
        float_format="%.3f"))

    hf, adam = curves["DNN / HF"], curves["DNN / Adam"]
    best = min(adam, key=lambda r: r["heldout_mse"])
    print("\nHF vs Adam (same network, init, data; held-out MSE during training):")
    print(f"{'':6s}{'seconds':>10s}{'epochs':>10s}{'heldout_mse':>14s}")
    for label, curve in (("HF", hf), ("Adam", adam)):
        step = max(1, len(curve) // 8)
        for row in curve[::step] + [curve[-1]]:
            print(f"{label:6s}{row['seconds']:10.1f}{row['epochs']:10.1f}{row['heldout_mse']:14.6f}")
    t_hf = time_to_reach(hf, best["heldout_mse"])
    hf_best = min(hf, key=lambda r: r["heldout_mse"])
    print(f"Adam's best held-out MSE {best['heldout_mse']:.6f} at {best['seconds']:.1f} s ({best['epochs']:.1f} epochs)")
    if t_hf is not None:
        print(f"HF reached it at {t_hf:.1f} s: {t_hf / best['seconds']:.2f}x Adam's time")
    else:
        print(f"HF did not reach it within {hf[-1]['seconds']:.0f} s: HF's best {hf_best['heldout_mse']:.6f} at "
              f"{hf_best['seconds']:.1f} s ({hf_best['heldout_mse'] / best['heldout_mse']:.2f}x Adam's best error); "
              f"Adam reached HF's best at {time_to_reach(adam, hf_best['heldout_mse']):.1f} s")
    mean = results["DNN / HF"]["features.mean_image_mse.heldout"]
    for label, curve in (("HF", hf), ("Adam", adam)):
        t = time_to_reach(curve, 0.8 * mean)
        print(f"{label} below 0.8x the mean image's error ({0.8 * mean:.5f}): "
              + (f"at {t:.1f} s" if t is not None else "never"))
    print(f"\nfeature extraction: DNN {results['DNN / HF']['features.images_per_s']:.0f} images/s, "
          f"SOM 5x5 {results['SOM 5x5']['features.images_per_s']:.0f}, spatial "
          f"{results['spatial']['features.images_per_s']:.0f} images/s")
    print(f"HF: {results['DNN / HF']['features.seconds_per_iteration']:.2f} s per iteration "
          f"({hf[-1]['step']} iterations in {hf[-1]['seconds']:.0f} s)")


if __name__ == "__main__":
    main()
