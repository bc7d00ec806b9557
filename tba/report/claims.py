"""The numbers behind each figure, per seed, and the paper's claims checked against them.

Every number comes from a primary run of the selection (tba/report/runs.py): an MLflow
metric, or a quantity computed from a table artifact the run logged (`tables/pb.csv`).
`numbers()` returns one row per (figure, quantity, features, seed) with the run id and the
metric key (or the artifact) it came from; `claims()` states each claim of the paper, the
paper's number where the text gives one, this project's mean and 95 % interval over seeds,
and whether the claim holds here.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Callable

import numpy as np
import pandas as pd
from scipy import stats as sps

from tba.config import EvalConfig
from tba.evaluation.methods import builtin as builtin_methods
from tba.evaluation.scoring import metric_prefix  # how evaluate names a method's metrics
from tba.model import pb as pb_analysis

TOOLS = ("bare", "I", "T", "L", "J", "Y", "C")
TRAINED, UNSEEN = ("bare", "I", "T"), ("L", "J", "Y", "C")
# Takahashi et al. (2015), section 5.3: PB variance of each tool after training / recognition
PAPER_PB_VARIANCE = {"bare": 1.41, "I": 3.17, "T": 4.00, "L": 3.87, "J": 5.43, "Y": 6.89, "C": 3.32}
VARIANCE_RHO = 0.7  # Spearman rho with the paper's PB variances at which their order counts as kept
CLUSTERED = 0.25  # silhouette above which groups count as clusters (Kaufman & Rousseeuw: "weak structure")
NOT_A_COPY_RAD = 0.05  # RMS joint distance (rad, ~3 deg) above which a generated trajectory is a new one
SMALL_R, LARGE_R = "r2", "r4"  # the paper's two radii are lost; the design quotes R = 2 and 4 px
# the tool pairs whose PB centroids the paper compares (Fig. 16)
CLAIMED_PAIRS = (("bare", "I"), ("bare", "T"), ("I", "T"), ("L", "I"), ("L", "T"), ("C", "L"), ("J", "L"))
# every method a run may hold, in the order tables and legends show them: the default run's
# (eval.methods, the planner first), then the other built-in ones (tba/evaluation/methods/)
METHODS = tuple(dict.fromkeys([*EvalConfig().methods, *(m.name for m in builtin_methods())]))
REPLAN_GAIN = 0.15  # issue 19: re-planning at least 15 points above the paper's plan, paired p < 0.05
CHAIN = ("features", "fidelity", "consistency")  # the links of the chain, in pixels (tba/evaluation/chain.py)

# the body's feature errors on the trained tools' training sequences, before and after PB:
# their shares common to a tool and to a motion, beside the tool share's chance level
RESIDUAL_SHARES = tuple(f"residual.{w}.{q}" for w in ("before", "after")
                        for q in ("mse", "tool_share", "tool_share_chance", "motion_share", "rest_share",
                                  *(f"tool_share.{t}" for t in TRAINED)))

Artifact = Callable[[str, str], Path]  # (run_id, artifact path) -> local file


def over_seeds(values) -> tuple[float, float, float]:
    """Mean and Student-t 95 % interval over independent replicates (NaN bounds for one)."""
    v = np.asarray([x for x in values if np.isfinite(x)], float)
    if len(v) == 0:
        return float("nan"), float("nan"), float("nan")
    m = float(v.mean())
    if len(v) < 2:
        return m, float("nan"), float("nan")
    half = float(sps.t.ppf(0.975, len(v) - 1) * v.std(ddof=1) / np.sqrt(len(v)))
    return m, m - half, m + half


# --------------------------------------------------------------------------- numbers per seed
def _metric(rows: list, figure: str, quantity: str, run: pd.Series, key: str) -> None:
    """The run's metric `key`, when it logged one (a goal set without the bare hand has no
    bare-hand success, say)."""
    value = run.get(f"metrics.{key}")
    if value is not None and pd.notna(value):
        rows.append({"figure": figure, "quantity": quantity, "features": run.features, "seed": int(run.seed),
                     "value": float(value), "run_id": run.run_id, "source": key})


def _derived(rows: list, figure: str, quantity: str, run: pd.Series, value: float, source: str) -> None:
    rows.append({"figure": figure, "quantity": quantity, "features": run.features, "seed": int(run.seed),
                 "value": float(value), "run_id": run.run_id, "source": source})


FEATURE_METRICS = {  # quantity -> metric of the features run
    "recon_mse.heldout": "features.recon_mse.heldout", "mean_image_mse.heldout": "features.mean_image_mse.heldout",
    "recon_mse.unseen": "features.recon_mse.unseen", "mean_image_mse.unseen": "features.mean_image_mse.unseen",
    "moved_object_px": "features.moved_object_error_px.heldout",
    "moved_object_start_px": "features.moved_object_start_px.heldout",
    "tool_id_accuracy": "features.tool_id_accuracy.trained", "tool_id_chance": "features.tool_id_chance.trained",
}


def pb_quantities(table: pd.DataFrame, seed: int) -> dict[str, float]:
    """From a tools run's pb.csv: silhouette of the trained sequences by tool, the same with
    the tool labels shuffled (the chance baseline), and distances between tool centroids."""
    cols = [c for c in table.columns if re.fullmatch(r"pb\d+", c)]
    train = table[table.role == "train"]
    out = {"silhouette.trained": pb_analysis.silhouette(train[cols].to_numpy(), train.tool.to_numpy())}
    rng = np.random.default_rng(seed)
    out["silhouette.shuffled"] = pb_analysis.silhouette(train[cols].to_numpy(),
                                                        rng.permutation(train.tool.to_numpy()))
    centroids = {t: g[cols].to_numpy().mean(0) for t, g in table.groupby("tool")}
    for a in centroids:
        for b in centroids:
            if a < b:
                out[f"centroid_distance.{a}.{b}"] = float(np.linalg.norm(centroids[a] - centroids[b]))
    return out


def centroid_distance(q: dict, a: str, b: str) -> float:
    return q.get(f"centroid_distance.{min(a, b)}.{max(a, b)}", np.nan)


def numbers(sel, artifact: Artifact) -> pd.DataFrame:
    rows: list[dict] = []
    for _, run in sel.primary.iterrows():
        e = run.experiment
        if e == "fig10_12":
            for q, key in FEATURE_METRICS.items():
                _metric(rows, e, q, run, key)
        elif e in ("fig13", "fig14", "fig15_16"):
            table = pd.read_csv(artifact(run.run_id, "tables/pb.csv"))
            derived = pb_quantities(table, int(run.seed))
            if e == "fig15_16":
                for t in TOOLS:
                    _metric(rows, e, f"variance.{t}", run, f"pb.variance.{t}")
                for a, b in CLAIMED_PAIRS:
                    q = f"centroid_distance.{min(a, b)}.{max(a, b)}"
                    _derived(rows, e, q, run, derived[q], "tables/pb.csv")
            else:
                _metric(rows, e, "silhouette.trained", run, "pb.silhouette.trained")
                _derived(rows, e, "silhouette.shuffled", run, derived["silhouette.shuffled"], "tables/pb.csv")
                _metric(rows, e, "same_motion_ratio.trained", run, "pb.same_motion_ratio.trained")
                for q in RESIDUAL_SHARES:  # what PB is asked to explain (tba/model/decomposition.py)
                    _metric(rows, e, q, run, f"pb.{q}")
        elif e in ("fig17", "fig18_22"):
            for m in METHODS:
                for r in (SMALL_R, LARGE_R):
                    _metric(rows, e, f"{m}.success.all.{r}", run, f"{metric_prefix(m)}.success.all.{r}")
                    if m == "plan":
                        for t in TOOLS:
                            _metric(rows, e, f"plan.success.{t}.{r}", run, f"eval.success.{t}.{r}")
                    if m != "plan":
                        for k in ("p", "p_holm", "diff", "diff_lo", "diff_hi"):  # p raw and Holm-adjusted
                            _metric(rows, e, f"compare.{m}.all.{r}.{k}", run, f"eval.compare.{m}.all.{r}.{k}")
            _metric(rows, e, "goals.all", run, "eval.goals.all")
            for link in CHAIN:
                for k in (f"{link}_px", f"{link}_baseline_px"):
                    _metric(rows, e, f"chain.{k}.all", run, f"eval.chain.{k}.all")
        elif e == "fig23":
            _metric(rows, e, "trajectory_distance_rad.median", run, "eval.trajectory_distance_rad.median")
    return pd.DataFrame(rows, columns=["figure", "quantity", "features", "seed", "value", "run_id", "source"])


def summary(nums: pd.DataFrame) -> pd.DataFrame:
    """Mean and 95 % interval over seeds of every (figure, quantity, features)."""
    rows = []
    for (fig, q, feat), g in nums.groupby(["figure", "quantity", "features"], sort=False):
        m, lo, hi = over_seeds(g.value)
        rows.append({"figure": fig, "quantity": q, "features": feat, "mean": m, "lo": lo, "hi": hi,
                     "seeds": len(g), "per_seed": " ".join(f"{v:.4g}" for v in g.sort_values("seed").value)})
    return pd.DataFrame(rows)


# --------------------------------------------------------------------------- the claims
def _values(nums: pd.DataFrame, fig: str, q: str, feat: str = "dnn") -> pd.Series:
    g = nums[(nums.figure == fig) & (nums.quantity == q) & (nums.features == feat)]
    return g.set_index("seed").value.sort_index()


def fmt(values: pd.Series, pct: bool = False, digits: int = 3) -> str:
    """'mean (lo..hi)' over seeds, percent for rates."""
    m, lo, hi = over_seeds(values)
    if not np.isfinite(m):
        return "n/a"
    scale, unit = (100, " %") if pct else (1, "")
    f = (lambda x: f"{scale * x:.0f}") if pct else (lambda x: f"{x:.{digits}g}")
    return f"{f(m)}{unit}" + (f" ({f(lo)}..{f(hi)})" if np.isfinite(lo) else "")


def _claim(fig, claim, paper, here, holds) -> dict:
    return {"figure": fig, "claim": claim, "paper": paper, "here": here,
            "holds": "n/a" if holds is None else ("yes" if holds else "no")}


def _all(series: pd.Series, test) -> bool | None:
    return None if series.empty or series.isna().all() else bool(test(series).all())


def claims(nums: pd.DataFrame) -> pd.DataFrame:
    c = []
    v = lambda *a: _values(nums, *a)  # noqa: E731
    # Figs 10-12: the extractors
    dnn, som, mean = v("fig10_12", "recon_mse.heldout"), v("fig10_12", "recon_mse.heldout", "som"), \
        v("fig10_12", "mean_image_mse.heldout")
    c.append(_claim("fig10_12", "the DNN reconstructs images better than the SOM", "Figs 11-12 (qualitative)",
                    f"held-out MSE DNN {fmt(dnn)}, SOM {fmt(som)}; mean image {fmt(mean)}",
                    _all(dnn - som.reindex(dnn.index), lambda d: d < 0)))
    dpx, spx, base = v("fig10_12", "moved_object_px"), v("fig10_12", "moved_object_px", "som"), \
        v("fig10_12", "moved_object_start_px")
    c.append(_claim("fig10_12", "DNN features locate the object; the SOM's are unclear", "section 5.2 (qualitative)",
                    f"moved object's position from features, error px: DNN {fmt(dpx)}, SOM {fmt(spx)}; "
                    f"its start position {fmt(base)}",
                    _all(pd.concat([dpx - spx.reindex(dpx.index), dpx - base.reindex(dpx.index)]), lambda d: d < 0)))
    ru, mu = v("fig10_12", "recon_mse.unseen"), v("fig10_12", "mean_image_mse.unseen")
    c.append(_claim("fig10_12", "unknown tools' shapes are recovered by the DNN", "Fig. 12 (qualitative)",
                    f"unseen tools' MSE {fmt(ru)} vs their mean image's {fmt(mu)}",
                    _all(ru - mu.reindex(ru.index), lambda d: d < 0)))
    # Figs 13-14: PB with all vs contact babbling
    s_all, s_con = v("fig13", "silhouette.trained"), v("fig14", "silhouette.trained")
    shuf = v("fig14", "silhouette.shuffled")
    c.append(_claim("fig13", f"with all babbling PB does not cluster by tool (silhouette <= {CLUSTERED})",
                    "Fig. 13 (qualitative)", f"silhouette {fmt(s_all)}; shuffled tools {fmt(v('fig13', 'silhouette.shuffled'))}",
                    _all(s_all, lambda s: s <= CLUSTERED)))
    c.append(_claim("fig14", f"with contact-only babbling PB clusters by tool (silhouette > {CLUSTERED} and above "
                             "all babbling's)", "Fig. 14 (qualitative)",
                    f"silhouette {fmt(s_con)} vs all babbling {fmt(s_all)}; shuffled tools {fmt(shuf)}",
                    _all(pd.concat([s_con - CLUSTERED, s_con - s_all.reindex(s_con.index)]), lambda d: d > 0)))
    # Figs 15-16: PB of trained and recognised tools
    var = {t: v("fig15_16", f"variance.{t}") for t in TOOLS}
    trained_var = pd.concat([var[t] for t in TRAINED], axis=1).mean(axis=1)
    unseen_var = pd.concat([var[t] for t in UNSEEN], axis=1).mean(axis=1)
    p_tr = np.mean([PAPER_PB_VARIANCE[t] for t in TRAINED])
    p_un = np.mean([PAPER_PB_VARIANCE[t] for t in UNSEEN])
    c.append(_claim("fig15_16", "recognised (unseen) tools' PB vary more than trained tools'",
                    f"mean variance {p_un:.2f} vs {p_tr:.2f}", f"{fmt(unseen_var)} vs {fmt(trained_var)}",
                    _all(unseen_var - trained_var, lambda d: d > 0)))
    varframe = pd.concat(var, axis=1)
    c.append(_claim("fig15_16", "the bare hand's PB varies least", "1.41 (others 3.17-6.89)",
                    f"{fmt(var['bare'])} (others' mean {fmt(varframe.drop(columns='bare').mean(axis=1))})",
                    None if varframe.empty else bool((varframe.idxmin(axis=1) == "bare").all())))
    rho = pd.Series({s: sps.spearmanr([PAPER_PB_VARIANCE[t] for t in TOOLS], row[list(TOOLS)]).statistic
                     for s, row in varframe.iterrows()}) if not varframe.empty else pd.Series(dtype=float)
    c.append(_claim("fig15_16", "the tools' PB variances rank as the paper's", "Spearman rho 1 by definition",
                    f"Spearman rho with the paper's variances {fmt(rho, digits=2)}",
                    _all(rho, lambda r: r >= VARIANCE_RHO)))
    d = lambda a, b: v("fig15_16", f"centroid_distance.{min(a, b)}.{max(a, b)}")  # noqa: E731
    # the paper: "the PB values of the bare hand and I-shaped tools are similar" (the bare hand's
    # nearest trained tool is I; I-T, a pair without the bare hand, is shown and not compared)
    c.append(_claim("fig15_16", "the bare hand's PB is nearest I's among the trained tools", "Fig. 16",
                    f"centroid distance bare-I {fmt(d('bare', 'I'))}, bare-T {fmt(d('bare', 'T'))} "
                    f"(I-T {fmt(d('I', 'T'))})",
                    _all(d("bare", "I") - d("bare", "T"), lambda x: x < 0)))
    c.append(_claim("fig15_16", "L lies between I and T", "Fig. 16",
                    f"L-I {fmt(d('L', 'I'))}, L-T {fmt(d('L', 'T'))}, I-T {fmt(d('I', 'T'))}",
                    _all(pd.concat([d("L", "I") - d("I", "T"), d("L", "T") - d("I", "T")]), lambda x: x < 0)))
    c.append(_claim("fig15_16", "C is closer to L than J is", "Fig. 16",
                    f"C-L {fmt(d('C', 'L'))} vs J-L {fmt(d('J', 'L'))}",
                    _all(d("C", "L") - d("J", "L"), lambda x: x < 0)))
    # Fig. 17: success against radius
    for r, paper, test in ((SMALL_R, "about 20-35 %", lambda s: s >= 0.20), (LARGE_R, "over 50 %", lambda s: s > 0.5)):
        plan = v("fig17", f"plan.success.all.{r}")
        base = ", ".join(f"{m} {fmt(v('fig17', f'{m}.success.all.{r}'), pct=True)}" for m in METHODS[1:]
                         if len(v("fig17", f"{m}.success.all.{r}")))
        c.append(_claim("fig17", f"success within R = {r[1:]} px", paper,
                        f"planner {fmt(plan, pct=True)} (baselines: {base})", _all(plan, test)))
    for r in (SMALL_R, LARGE_R):  # beyond the paper: re-planning from what the camera sees (issue 19)
        gain, p = -v("fig17", f"compare.replan.all.{r}.diff"), v("fig17", f"compare.replan.all.{r}.p_holm")
        if len(gain):
            c.append(_claim("fig17", f"re-planning beats the paper's blind plan by at least {100 * REPLAN_GAIN:.0f} "
                                     f"points within R = {r[1:]} px (paired, Holm-adjusted p < 0.05)",
                            "not in the paper", f"replan - plan {fmt(gain, pct=True)}; p per seed "
                            f"{' '.join(f'{x:.2g}' for x in p)}",
                            bool((gain >= REPLAN_GAIN).all() and (p.reindex(gain.index) < 0.05).all())))
    links = "; ".join(f"{k} {fmt(v('fig17', f'chain.{k}_px.all'))} px (baseline "
                      f"{fmt(v('fig17', f'chain.{k}_baseline_px.all'))})" for k in CHAIN)
    fid, start = v("fig17", "chain.fidelity_px.all"), v("fig17", "chain.fidelity_baseline_px.all")
    c.append(_claim("fig17", "the body model predicts where a motion leaves the object (median final error of the "
                             "goals' own motions <= 1.5 px and <= half the object-stays baseline's)",
                    "not measured in the paper", f"chain medians: {links}",
                    _all(pd.concat([fid - 1.5, fid - 0.5 * start.reindex(fid.index)]), lambda x: x <= 0)))
    tr = pd.concat([v("fig17", f"plan.success.{t}.{LARGE_R}") for t in TRAINED], axis=1).mean(axis=1)
    un = pd.concat([v("fig17", f"plan.success.{t}.{LARGE_R}") for t in UNSEEN], axis=1).mean(axis=1)
    c.append(_claim("fig17", "untrained tools succeed as often as trained ones (within 5 points, R = 4 px)",
                    "over 50 % also for L, J, Y, C", f"unseen {fmt(un, pct=True)} vs trained {fmt(tr, pct=True)}",
                    _all(un - tr, lambda x: x >= -0.05)))
    dn, sm = v("fig17", f"plan.success.all.{LARGE_R}"), v("fig17", f"plan.success.all.{LARGE_R}", "som")
    c.append(_claim("fig17", "DNN features beat the SOM's on the task (R = 4 px)", "section 5.2: the DNN is superior",
                    f"DNN {fmt(dn, pct=True)} vs SOM {fmt(sm, pct=True)}", _all(dn - sm.reindex(dn.index), lambda x: x > 0)))
    # Figs 18-22: example motions; from an untrained start
    plan, none = v("fig18_22", f"plan.success.all.{LARGE_R}"), v("fig18_22", f"none.success.all.{LARGE_R}")
    p, holm = v("fig18_22", f"compare.none.all.{LARGE_R}.p"), v("fig18_22", f"compare.none.all.{LARGE_R}.p_holm")
    held = holm if len(holm) else p  # runs made before the Holm adjustment carry the raw p only
    c.append(_claim("fig18_22", "from an untrained start, motions bring the object near the goal (planner beats "
                                "no motion, Holm-adjusted p < 0.05, R = 4 px)", "Fig. 22 (one example)",
                    f"planner {fmt(plan, pct=True)} vs no motion {fmt(none, pct=True)}; p per seed "
                    f"{' '.join(f'{x:.2g}' for x in p)}, Holm-adjusted {' '.join(f'{x:.2g}' for x in holm) or 'n/a'}",
                    _all(held, lambda x: x < 0.05)))
    # Fig. 23: generated vs training trajectories
    dist = v("fig23", "trajectory_distance_rad.median")
    c.append(_claim("fig23", f"generated motions differ from the training ones (median RMS distance to the nearest "
                             f"training trajectory > {NOT_A_COPY_RAD} rad)", "Fig. 23 (examples)",
                    f"{fmt(dist)} rad", _all(dist, lambda x: x > NOT_A_COPY_RAD)))
    return pd.DataFrame(c)
