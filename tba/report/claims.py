"""The numbers behind each figure, per seed, and the paper's claims checked against them.

Every number comes from a primary run of the selection (tba/report/runs.py): an MLflow
metric, or a quantity computed from a table artifact the run logged (`tables/pb.csv`).
`numbers()` returns one row per (figure, quantity, features, seed) with the run id and the
metric key (or the artifact) it came from; `claims()` states each claim of the paper, the
paper's number where the text gives one, this project's mean and 95 % interval over seeds,
the threshold and the test that decide it, and whether the claim holds here. Intervals
and paired tests over seeds are tba/report/intervals.py's; comparisons on the goals
tba/report/goals.py's.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Callable

import numpy as np
import pandas as pd
from scipy import stats as sps

from tba.evaluation import methods as methods_
from tba.experiments import TASKS
from tba.evaluation.figures import NOT_A_COPY_RAD  # Fig. 23's threshold, drawn there
from tba.evaluation.ladder import LADDER_SCORES, RUNGS  # the forward-model ladder (evaluate's eval.ladder.*)
from tba.evaluation.scoring import metric_prefix  # how evaluate names a method's metrics
from tba.model import pb as pb_analysis
from tba.report import goals
from tba.report.intervals import NONNEG, SIGNED, bounds, over_seeds, paired_over_seeds

TOOLS = ("bare", "I", "T", "L", "J", "Y", "C")
TRAINED, UNSEEN = ("bare", "I", "T"), ("L", "J", "Y", "C")
TRAINED_TOOLS = ("I", "T")  # the trained tools proper: the bare hand holds none
ALPHA = 0.05  # every paired test's level
# Takahashi et al. (2015), section 5.3: PB variance of each tool after training / recognition
PAPER_PB_VARIANCE = {"bare": 1.41, "I": 3.17, "T": 4.00, "L": 3.87, "J": 5.43, "Y": 6.89, "C": 3.32}
VARIANCE_RHO = 0.7  # Spearman rho with the paper's PB variances at which their order counts as kept
CLUSTERED = 0.25  # silhouette above which groups count as clusters (Kaufman & Rousseeuw: "weak structure")
SMALL_R, LARGE_R = "r2", "r4"  # the paper's two radii are lost; the design quotes R = 2 and 4 px
# the tool pairs whose PB centroids the paper compares (Fig. 16)
CLAIMED_PAIRS = (("bare", "I"), ("bare", "T"), ("I", "T"), ("L", "I"), ("L", "T"), ("C", "L"), ("J", "L"))
# every method a run may hold, in the order tables and legends show them: the default run's
# (eval.methods, the planner first), then the other built-in ones (tba/evaluation/methods/)
METHODS = tuple(dict.fromkeys([*methods_.defaults(), *(m.name for m in methods_.builtin())]))
REPLAN_GAIN = 0.15  # issue 19: re-planning at least 15 points above the paper's plan, paired p < 0.05
BEST_GAIN = 0.08  # issue 46: the best recipe's planner at least 8 points above the nearest training motion
FIDELITY_RATIO = 0.5  # issue 46: the best recipe's body places a goal's object at <= 0.5x "it stays"
CHAIN = ("features", "fidelity", "consistency")  # the links of the chain, in pixels (tba/evaluation/chain.py)

# the body's feature errors on the trained tools' training sequences, before and after PB:
# their shares common to a tool and to a motion, beside the tool share's chance level
RESIDUAL_SHARES = tuple(f"residual.{w}.{q}" for w in ("before", "after")
                        for q in ("mse", "tool_share", "tool_share_chance", "motion_share", "rest_share",
                                  *(f"tool_share.{t}" for t in TRAINED)))

Artifact = Callable[[str, str], Path]  # (run_id, artifact path) -> local file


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
    out = {"silhouette.trained": pb_analysis.silhouette(train[cols].to_numpy(), train.tool.to_numpy()),
           "silhouette.planted": pb_analysis.planted_silhouette(train[cols].to_numpy(), train.tool.to_numpy())}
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
                for q in ("silhouette.shuffled", "silhouette.planted"):  # the chance level; the positive control
                    _derived(rows, e, q, run, derived[q], "tables/pb.csv")
                _metric(rows, e, "same_motion_ratio.trained", run, "pb.same_motion_ratio.trained")
                for q in RESIDUAL_SHARES:  # what PB is asked to explain (tba/model/decomposition.py)
                    _metric(rows, e, q, run, f"pb.{q}")
        elif e in TASKS:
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
            _metric(rows, e, "cm_per_px", run, "eval.cm_per_px")
            if e == "fig17":
                _goal_tests(rows, sel, artifact, run)
            for link in CHAIN:
                for k in (f"{link}_px", f"{link}_baseline_px"):
                    _metric(rows, e, f"chain.{k}.all", run, f"eval.chain.{k}.all")
            for rung in RUNGS:  # link (b) rung by rung, on held-out babbling
                for k in LADDER_SCORES:
                    _metric(rows, e, f"ladder.{rung}.{k}", run, f"eval.ladder.{rung}.{k}")
        elif e == "fig23":
            for q in ("median", "success.median", "goal_motion.median"):  # all plans, successful ones, the goals'
                _metric(rows, e, f"trajectory_distance_rad.{q}", run, f"eval.trajectory_distance_rad.{q}")
    return pd.DataFrame(rows, columns=["figure", "quantity", "features", "seed", "value", "run_id", "source"])


def _goal_tests(rows: list, sel, artifact: Artifact, run: pd.Series) -> None:
    """From a Fig. 17 run's per-goal table: the untrained tools' planner success against the
    trained tools' (I, T: the bare hand holds none) on the same motions; for the DNN's run, its
    success against the SOM's run of the same seed on the same goals."""
    src = "tables/goals.csv"
    table = pd.read_csv(artifact(run.run_id, src))
    radius = float(LARGE_R[1:])
    for k, x in goals.tool_groups(table, UNSEEN, TRAINED_TOOLS, radius).items():
        _derived(rows, "fig17", f"unseen_minus_trained.plan.{LARGE_R}.{k}", run, x, src)
    som = sel.run("fig17", "som", int(run.seed)) if run.features == "dnn" else None
    if som is not None:
        other = pd.read_csv(artifact(som.run_id, src))
        for k, x in goals.extractors(table, other, radius).items():
            _derived(rows, "fig17", f"dnn_minus_som.plan.all.{LARGE_R}.{k}", run, x, f"{src} of runs {run.run_id} "
                     f"and {som.run_id}")


def summary(nums: pd.DataFrame) -> pd.DataFrame:
    """Mean and 95 % interval over seeds of every (figure, quantity, features), inside the
    quantity's range."""
    rows = []
    for (fig, q, feat), g in nums.groupby(["figure", "quantity", "features"], sort=False):
        m, lo, hi = over_seeds(g.value, bounds(q))
        rows.append({"figure": fig, "quantity": q, "features": feat, "mean": m, "lo": lo, "hi": hi,
                     "seeds": len(g), "per_seed": " ".join(f"{v:.4g}" for v in g.sort_values("seed").value)})
    return pd.DataFrame(rows)


# --------------------------------------------------------------------------- the claims
# the paper's reported success (section 5.4) at its two radii, and the least rate that matches it
PAPER_LEVELS = ((SMALL_R, "about 20-35 %", 0.20), (LARGE_R, "over 50 %", 0.5))


def _paper_levels(nums: pd.DataFrame, fig: str, feat: str, what: str, with_baselines: bool = False) -> list[dict]:
    """The claims that `fig`'s planner reaches the paper's success at each of its radii (what:
    the claim's words, {r} the radius), with the other methods' rates beside it if asked."""
    out = []
    for r, paper, low in PAPER_LEVELS:
        plan = _values(nums, fig, f"plan.success.all.{r}", feat)
        base = ", ".join(f"{m} {fmt(_values(nums, fig, f'{m}.success.all.{r}', feat), pct=True)}" for m in METHODS[1:]
                         if len(_values(nums, fig, f"{m}.success.all.{r}", feat)))
        out.append(_claim(fig, what.format(r=r[1:]), paper,
                          f"planner {fmt(plan, pct=True)}" + (f" (baselines: {base})" if with_baselines else ""),
                          f"success >= {100 * low:.0f} %", "in every seed", _all(plan, lambda s: s >= low)))
    return out


def _values(nums: pd.DataFrame, fig: str, q: str, feat: str = "dnn") -> pd.Series:
    """The quantity's value per seed, named for it (fmt finds its range by the name)."""
    g = nums[(nums.figure == fig) & (nums.quantity == q) & (nums.features == feat)]
    return g.set_index("seed").value.sort_index().rename(q)


def fmt(values: pd.Series, pct: bool = False, digits: int = 3, rng: tuple[float, float] | None = None) -> str:
    """'mean (lo..hi)' over seeds, percent for rates; the interval inside the range of the
    quantity the series is named for, or of `rng` for a series derived from several."""
    if rng is None:
        if values.name is None:
            raise ValueError("fmt: a derived series needs its range (rng=intervals.UNIT, NONNEG, SIGNED or FREE)")
        rng = bounds(str(values.name))
    m, lo, hi = over_seeds(values, rng)
    if not np.isfinite(m):
        return "n/a"
    scale, unit = (100, " %") if pct else (1, "")
    f = (lambda x: f"{scale * x:.0f}") if pct else (lambda x: f"{x:.{digits}g}")
    return f"{f(m)}{unit}" + (f" ({f(lo)}..{f(hi)})" if np.isfinite(lo) else "")


def _claim(fig, claim, paper, here, threshold, test, holds) -> dict:
    return {"figure": fig, "claim": claim, "paper": paper, "here": here, "threshold": threshold, "test": test,
            "holds": "n/a" if holds is None else ("yes" if holds else "no")}


def _all(series: pd.Series, test) -> bool | None:
    return None if series.empty or series.isna().all() else bool(test(series).all())


def _both(*verdicts) -> bool | None:
    return None if any(v is None for v in verdicts) else all(verdicts)


PAIRED = f"paired t-test over seeds, two-sided, p < {ALPHA}"


def _less(a: pd.Series, b: pd.Series) -> tuple[bool | None, str]:
    """Whether a < b by the paired test over seeds (the mean gap below 0 and p < ALPHA), and
    the p as text; None (n/a) with fewer than two seeds."""
    p = paired_over_seeds(a, b)
    gap = (a - b.reindex(a.index)).mean()
    if not np.isfinite(p):
        return None, "no paired test: one seed"
    return bool(gap < 0 and p < ALPHA), f"p {p:.2g}"


def _per_seed(x: pd.Series) -> str:
    return " ".join(f"{v:.2g}" for v in x)


def claims(nums: pd.DataFrame) -> pd.DataFrame:
    c = []
    v = lambda *a: _values(nums, *a)  # noqa: E731
    # Figs 10-12: the extractors
    dnn, som, mean = v("fig10_12", "recon_mse.heldout"), v("fig10_12", "recon_mse.heldout", "som"), \
        v("fig10_12", "mean_image_mse.heldout")
    holds, p = _less(dnn, som)
    c.append(_claim("fig10_12", "the DNN reconstructs images better than the SOM", "Figs 11-12 (qualitative)",
                    f"held-out MSE DNN {fmt(dnn)}, SOM {fmt(som)} ({p}); mean image {fmt(mean)}",
                    "DNN's MSE below the SOM's", PAIRED, holds))
    dpx, spx, base = v("fig10_12", "moved_object_px"), v("fig10_12", "moved_object_px", "som"), \
        v("fig10_12", "moved_object_start_px")
    (h1, p1), (h2, p2) = _less(dpx, spx), _less(dpx, base)
    c.append(_claim("fig10_12", "DNN features locate the object; the SOM's are unclear", "section 5.2 (qualitative)",
                    f"moved object's position from features, error px: DNN {fmt(dpx)}, SOM {fmt(spx)} ({p1}); "
                    f"its start position {fmt(base)} ({p2})",
                    "DNN's error below the SOM's and below its start position's", f"{PAIRED}, each", _both(h1, h2)))
    ru, mu = v("fig10_12", "recon_mse.unseen"), v("fig10_12", "mean_image_mse.unseen")
    holds, p = _less(ru, mu)
    c.append(_claim("fig10_12", "unknown tools' shapes are recovered by the DNN", "Fig. 12 (qualitative)",
                    f"unseen tools' MSE {fmt(ru)} vs their mean image's {fmt(mu)} ({p})",
                    "the DNN's MSE on unseen tools below their mean image's", PAIRED, holds))
    # Figs 13-14: PB with all vs contact babbling
    s_all, s_con = v("fig13", "silhouette.trained"), v("fig14", "silhouette.trained")
    planted = v("fig13", "silhouette.planted")
    seen = _all(planted, lambda s: s > CLUSTERED)  # could this silhouette see clusters at all?
    c.append(_claim("fig13", "with all babbling PB does not cluster by tool", "Fig. 13 (qualitative)",
                    f"silhouette {fmt(s_all)}; shuffled tools {fmt(v('fig13', 'silhouette.shuffled'))}; "
                    f"the same rows with a planted {pb_analysis.PLANTED_SD:g}-SD tool effect {fmt(planted)}",
                    f"silhouette <= {CLUSTERED} in every seed",
                    f"positive control: the planted effect's silhouette > {CLUSTERED} in every seed (else n/a)",
                    None if not seen else _all(s_all, lambda s: s <= CLUSTERED)))
    holds, p = _less(s_all, s_con)
    c.append(_claim("fig14", "with contact-only babbling PB clusters by tool", "Fig. 14 (qualitative)",
                    f"silhouette {fmt(s_con)} vs all babbling {fmt(s_all)} ({p}); shuffled tools "
                    f"{fmt(v('fig14', 'silhouette.shuffled'))}",
                    f"silhouette > {CLUSTERED} in every seed, and above all babbling's", PAIRED,
                    _both(_all(s_con, lambda s: s > CLUSTERED), holds)))
    # Figs 15-16: PB of trained and recognised tools
    var = {t: v("fig15_16", f"variance.{t}") for t in TOOLS}
    trained_var = pd.concat([var[t] for t in TRAINED], axis=1).mean(axis=1)
    unseen_var = pd.concat([var[t] for t in UNSEEN], axis=1).mean(axis=1)
    p_tr = np.mean([PAPER_PB_VARIANCE[t] for t in TRAINED])
    p_un = np.mean([PAPER_PB_VARIANCE[t] for t in UNSEEN])
    holds, p = _less(trained_var, unseen_var)
    c.append(_claim("fig15_16", "recognised (unseen) tools' PB vary more than trained tools'",
                    f"mean variance {p_un:.2f} vs {p_tr:.2f}",
                    f"{fmt(unseen_var, rng=NONNEG)} vs {fmt(trained_var, rng=NONNEG)} ({p})",
                    "the unseen tools' mean variance above the trained tools' (bare, I, T)", PAIRED, holds))
    varframe = pd.concat(var, axis=1)
    c.append(_claim("fig15_16", "the bare hand's PB varies least", "1.41 (others 3.17-6.89)",
                    f"{fmt(var['bare'])} (others' mean {fmt(varframe.drop(columns='bare').mean(axis=1), rng=NONNEG)})",
                    "the bare hand's variance the smallest of the seven", "in every seed",
                    None if varframe.empty else bool((varframe.idxmin(axis=1) == "bare").all())))
    rho = pd.Series({s: sps.spearmanr([PAPER_PB_VARIANCE[t] for t in TOOLS], row[list(TOOLS)]).statistic
                     for s, row in varframe.iterrows()}, dtype=float)
    c.append(_claim("fig15_16", "the tools' PB variances rank as the paper's", "Spearman rho 1 by definition",
                    f"Spearman rho with the paper's variances {fmt(rho, digits=2, rng=SIGNED)}",
                    f"Spearman rho >= {VARIANCE_RHO}", "in every seed", _all(rho, lambda r: r >= VARIANCE_RHO)))
    d = lambda a, b: v("fig15_16", f"centroid_distance.{min(a, b)}.{max(a, b)}")  # noqa: E731
    # the paper: "the PB values of the bare hand and I-shaped tools are similar" (the bare hand's
    # nearest trained tool is I; I-T, a pair without the bare hand, is shown and not compared)
    holds, p = _less(d("bare", "I"), d("bare", "T"))
    c.append(_claim("fig15_16", "the bare hand's PB is nearest I's among the trained tools", "Fig. 16",
                    f"centroid distance bare-I {fmt(d('bare', 'I'))}, bare-T {fmt(d('bare', 'T'))} ({p}) "
                    f"(I-T {fmt(d('I', 'T'))})", "bare-I below bare-T", PAIRED, holds))
    (h1, p1), (h2, p2) = _less(d("L", "I"), d("I", "T")), _less(d("L", "T"), d("I", "T"))
    c.append(_claim("fig15_16", "L lies between I and T", "Fig. 16",
                    f"L-I {fmt(d('L', 'I'))} ({p1}), L-T {fmt(d('L', 'T'))} ({p2}), I-T {fmt(d('I', 'T'))}",
                    "L-I and L-T both below I-T", f"{PAIRED}, each", _both(h1, h2)))
    holds, p = _less(d("C", "L"), d("J", "L"))
    c.append(_claim("fig15_16", "C is closer to L than J is", "Fig. 16",
                    f"C-L {fmt(d('C', 'L'))} vs J-L {fmt(d('J', 'L'))} ({p})", "C-L below J-L", PAIRED, holds))
    # Fig. 17: success against radius
    c += _paper_levels(nums, "fig17", "dnn", "success within R = {r} px", with_baselines=True)
    for r in (SMALL_R, LARGE_R):  # beyond the paper: re-planning from what the camera sees (issue 19)
        gain, p = -v("fig17", f"compare.replan.all.{r}.diff"), v("fig17", f"compare.replan.all.{r}.p_holm")
        if len(gain):
            c.append(_claim("fig17", f"re-planning beats the paper's blind plan within R = {r[1:]} px",
                            "not in the paper", f"replan - plan {fmt(gain, pct=True, rng=SIGNED)}; Holm-adjusted p "
                            f"per seed {_per_seed(p)}", f"a gain of at least {100 * REPLAN_GAIN:.0f} points",
                            f"cluster sign-flip test on the same goals, Holm over the run's comparisons, p < {ALPHA}; "
                            "in every seed",
                            bool((gain >= REPLAN_GAIN).all() and (p.reindex(gain.index) < ALPHA).all())))
    links = "; ".join(f"{k} {fmt(v('fig17', f'chain.{k}_px.all'))} px (baseline "
                      f"{fmt(v('fig17', f'chain.{k}_baseline_px.all'))})" for k in CHAIN)
    fid, start = v("fig17", "chain.fidelity_px.all"), v("fig17", "chain.fidelity_baseline_px.all")
    c.append(_claim("fig17", "the body model predicts where a motion leaves the object",
                    "not measured in the paper", f"chain medians: {links}",
                    "median final error of the goals' own motions <= 1.5 px and <= half the object-stays baseline's",
                    "in every seed", _all(pd.concat([fid - 1.5, fid - 0.5 * start.reindex(fid.index)]),
                                          lambda x: x <= 0)))
    q = f"unseen_minus_trained.plan.{LARGE_R}"
    gap, lo = v("fig17", f"{q}.diff"), v("fig17", f"{q}.diff_lo")
    c.append(_claim("fig17", f"untrained tools succeed as often as trained ones (R = {LARGE_R[1:]} px)",
                    "over 50 % also for L, J, Y, C",
                    f"unseen (L, J, Y, C) - trained (I, T) {fmt(gap, pct=True)}; lower bounds per seed "
                    f"{' '.join(f'{100 * x:+.0f}' for x in lo)} points",
                    "the gap's 95 % lower bound above -5 points (non-inferiority)",
                    "cluster bootstrap over the goals' motions; in every seed", _all(lo, lambda x: x >= -0.05)))
    q = f"dnn_minus_som.plan.all.{LARGE_R}"
    gap, p = v("fig17", f"{q}.diff"), v("fig17", f"{q}.p")
    dn, sm = v("fig17", f"plan.success.all.{LARGE_R}"), v("fig17", f"plan.success.all.{LARGE_R}", "som")
    c.append(_claim("fig17", f"DNN features beat the SOM's on the task (R = {LARGE_R[1:]} px)",
                    "section 5.2: the DNN is superior", f"DNN {fmt(dn, pct=True)} vs SOM {fmt(sm, pct=True)}; "
                    f"DNN - SOM {fmt(gap, pct=True)} on the same goals, p per seed {_per_seed(p)}",
                    "the DNN's planner ahead", f"cluster sign-flip test on the same goals, p < {ALPHA}; in every seed",
                    _all(pd.concat([-gap, p - ALPHA]), lambda x: x < 0)))
    # beyond the paper: Fig. 17's task with the best recipe (spatial keypoints, the tuned GRU body,
    # the motion planner), against the paper's levels and the nearest training motion
    b = lambda q: _values(nums, "fig17_best", q, "spatial")  # noqa: E731
    c += _paper_levels(nums, "fig17_best", "spatial", "the best recipe reaches the paper's success within R = {r} px")
    for r in (SMALL_R, LARGE_R):
        plan, near = b(f"plan.success.all.{r}"), b(f"nearest.success.all.{r}")
        gap, p = b(f"compare.nearest.all.{r}.diff"), b(f"compare.nearest.all.{r}.p_holm")  # diff: plan - nearest
        c.append(_claim("fig17_best", f"the best recipe's planner beats the nearest training motion within R = {r[1:]} px",
                        "not in the paper", f"planner {fmt(plan, pct=True)} vs nearest {fmt(near, pct=True)}: "
                        f"{fmt(gap, pct=True, rng=SIGNED)}; Holm-adjusted p per seed {_per_seed(p)}",
                        f"a gain of at least {100 * BEST_GAIN:.0f} points",
                        f"cluster sign-flip test on the same goals, Holm over the run's comparisons, p < {ALPHA}; "
                        "in every seed", bool((gap >= BEST_GAIN).all() and (p.reindex(gap.index) < ALPHA).all())
                        if len(gap) else None))
    fid, start = b("chain.fidelity_px.all"), b("chain.fidelity_baseline_px.all")
    c.append(_claim("fig17_best", "the best recipe's body predicts where a goal's motion leaves the object",
                    "not measured in the paper", f"link (b) {fmt(fid)} px against the object staying {fmt(start)} px",
                    f"at most {FIDELITY_RATIO}x the object-stays baseline", "in every seed",
                    _all(fid - FIDELITY_RATIO * start.reindex(fid.index), lambda x: x <= 0)))
    # Figs 18-22: example motions; from an untrained start
    for r in (SMALL_R, LARGE_R):
        plan, none = v("fig18_22", f"plan.success.all.{r}"), v("fig18_22", f"none.success.all.{r}")
        p, holm = v("fig18_22", f"compare.none.all.{r}.p"), v("fig18_22", f"compare.none.all.{r}.p_holm")
        held = holm if len(holm) else p  # runs made before the Holm adjustment carry the raw p only
        gap = v("fig18_22", f"compare.none.all.{r}.diff")  # plan - none
        c.append(_claim("fig18_22", f"from an untrained start, motions bring the object near the goal (R = {r[1:]} px)",
                        "Fig. 22 (one example)",
                        f"planner {fmt(plan, pct=True)} vs no motion {fmt(none, pct=True)}; p per seed {_per_seed(p)}, "
                        f"Holm-adjusted {_per_seed(holm) or 'n/a'}", "the planner ahead of no motion",
                        f"cluster sign-flip test on the same goals, Holm over the run's comparisons, p < {ALPHA}; "
                        "in every seed", _all(pd.concat([-gap, held - ALPHA]) if len(gap) else held - ALPHA,
                                              lambda x: x < 0)))
    # Fig. 23: generated vs training trajectories
    dist = v("fig23", "trajectory_distance_rad.success.median")
    which = "successful plans'"
    if dist.empty:  # runs from before the successful plans were told apart
        dist, which = v("fig23", "trajectory_distance_rad.median"), "every plan's"
    own = v("fig23", "trajectory_distance_rad.goal_motion.median")
    c.append(_claim("fig23", "generated motions differ from the training ones", "Fig. 23 (examples)",
                    f"{which} median RMS distance to the nearest training trajectory {fmt(dist)} rad"
                    + (f"; the goals' own motions' {fmt(own)} rad" if len(own) else ""),
                    f"> {NOT_A_COPY_RAD} rad (about 3 degrees)", "in every seed",
                    _all(dist, lambda x: x > NOT_A_COPY_RAD)))
    return pd.DataFrame(c)
