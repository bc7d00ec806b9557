"""Scoring executed motions: the per-goal table, success against radius with Wilson and
cluster intervals, the planner's paired comparisons with every other method (Holm-adjusted),
cost per method, and the summary lines evaluate prints (docs/method.md, "Evaluation")."""

from __future__ import annotations

import numpy as np
import pandas as pd

from tba.evaluation import stats
from tba.sim import visibility


def goal_set(cfg) -> str:
    """'trained' for the training protocol's starts, else what differs (Fig. 22's untrained starts)."""
    e = cfg.eval
    parts = []
    if any(e.object_offset):
        parts.append(f"offset={list(e.object_offset)}")
    if e.object_spread is not None:
        parts.append(f"spread={list(e.object_spread)}")
    if len(e.initial_poses):
        parts.append(f"poses={[list(p) for p in e.initial_poses]}")
    return "trained" if not parts else "untrained " + " ".join(parts)


def index_in_pose(sequence: np.ndarray, pose_index: np.ndarray, sequences_per_pose) -> np.ndarray:
    """Each babbled sequence's index i within its initial pose: tba/sim/babble.py's plan() lays
    sequences out pose by pose, and (seed, pose, i) alone draws a sequence's motion and object
    start, so sequence i of a pose is one motion in every data set of a seed, whatever its
    sequences_per_pose."""
    return np.asarray(sequence) - np.asarray(pose_index, np.int64) * np.asarray(sequences_per_pose)


def goal_table(cfg, gen, final: dict, cm_per_px: float) -> pd.DataFrame:
    """One row per (goal, method) the method attempted: everything a report needs to recompute every rate."""
    a = gen.arrays
    set_name = goal_set(cfg)
    per_pose = np.array([gen.goal_cfgs[t].babble.sequences_per_pose for t in a["tool"]])
    in_pose = index_in_pose(a["episode"], a["pose"], per_pose)
    frames = []
    for m in gen.methods:
        px = final[m]
        ok = np.isfinite(px[:, 0])
        err = np.linalg.norm(px - a["goal_px"], axis=-1)
        # where the method's own model said its motion leaves the object (methods that predict pixels)
        pred = a.get(f"{m}.predicted_px", np.full_like(px, np.nan))
        frames.append(pd.DataFrame({
            "tool": a["tool"], "goal_set": set_name, "goal": a["goal"], "episode": a["episode"], "pose": a["pose"],
            "in_pose": in_pose, "method": m,
            "start_u": a["start_px"][:, 0], "start_v": a["start_px"][:, 1],
            "goal_u": a["goal_px"][:, 0], "goal_v": a["goal_px"][:, 1],
            "achieved_u": px[:, 0], "achieved_v": px[:, 1],
            "predicted_u": pred[:, 0], "predicted_v": pred[:, 1],
            "error_px": err, "error_cm": err * cm_per_px,
            "start_x_cm": 100 * a["object_xy"][:, 0], "start_y_cm": 100 * a["object_xy"][:, 1],
            "goal_x_cm": 100 * a["goal_pos"][:, 0], "goal_y_cm": 100 * a["goal_pos"][:, 1],
            "goal_shift_px": np.linalg.norm(a["goal_px"] - a["start_px"], axis=-1),
            "planning_loss": a[f"{m}.loss"], "rollout_steps": a[f"{m}.steps"], "seconds": a[f"{m}.seconds"],
            # simulator episodes a method tried before it proposed (the oracle's candidates), plus its execution
            "sim_episodes": a.get(f"{m}.sim_episodes", np.zeros(len(err), np.int64)) + 1,
        })[ok])
    return pd.concat(frames, ignore_index=True)


def distance_to_trained_cm(cfg, xy: np.ndarray) -> np.ndarray:
    """(G,) how far each object start lies outside the training babbling's starts (a box
    scene.object.pos +- babble.object_spread), in cm; 0 inside it."""
    centre, half = np.array(cfg.scene.object.pos[:2], float), np.array(cfg.babble.object_spread, float)
    outside = np.maximum(np.abs(np.asarray(xy, float) - centre) - half, 0.0)  # (G, 2)
    return 100 * np.linalg.norm(outside, axis=1)


def motion_clusters(table: pd.DataFrame) -> np.ndarray:
    """(rows,) one id per goal episode's motion: sequence i of a pose has the same arm motion
    and object start for every tool (index_in_pose), so its rows share the id.
    Not the episode number (a goal set babbled with more sequences per pose, as the bare hand's
    often is, numbers them ahead of the others), nor the object start (Fig. 22 starts every goal at one place)."""
    keys = table[["pose", "in_pose"]].to_numpy(np.int64)
    return np.unique(keys, axis=0, return_inverse=True)[1].reshape(-1)


def metric_prefix(method: str) -> str:
    return "eval" if method == "plan" else f"eval.{method}"


def success_metrics(cfg, table: pd.DataFrame) -> tuple[dict, pd.DataFrame]:
    """eval[.<baseline>].success.<tool>.r<R> (+ .lo / .hi Wilson bounds) and
    eval[.<baseline>].final_error_px.<tool> (median), per tool and over all goals ("all")."""
    metrics, curves = {}, []
    groups = [((m, t), g.error_px) for (m, t), g in table.groupby(["method", "tool"], sort=False)]
    groups += [((m, "all"), g.error_px) for m, g in table.groupby("method", sort=False)]
    table = table.assign(motion=motion_clusters(table))
    episodes = {m: g.motion.to_numpy() for m, g in table.groupby("method", sort=False)}
    for (m, tool), errs in groups:
        p = metric_prefix(m)
        for r, rate, lo, hi in stats.success_curve(errs.to_numpy(), cfg.eval.radii):
            name = f"{p}.success.{tool}.{stats.radius_name(r)}"
            metrics[name], metrics[name + ".lo"], metrics[name + ".hi"] = rate, lo, hi
            curves.append({"method": m, "tool": tool, "radius": r, "rate": rate, "low": lo, "high": hi})
            if tool == "all":  # the tools share their episodes: resample whole episodes
                metrics[name + ".cluster_lo"], metrics[name + ".cluster_hi"] = stats.cluster_rate_interval(
                    errs.to_numpy() <= r, episodes[m])
        metrics[f"{p}.final_error_px.{tool}"] = float(np.median(errs))
        metrics[f"{p}.goals.{tool}"] = float(len(errs))
    return metrics, pd.DataFrame(curves)


def paired_metrics(cfg, table: pd.DataFrame) -> dict:
    """The planner against each baseline on the same goals at each headline radius:
    eval.compare.<baseline>.<tool>.r<R>.{diff, diff_lo, diff_hi, p, p_holm, only_plan, only_baseline};
    each method of eval.compare_also against every other method likewise, as
    eval.compare_<method>.<baseline>... ("plan" in the names then stands for that method).

    Per tool the goals are independent episodes: exact McNemar, paired bootstrap. Over all
    tools ("all") an episode recurs once per tool: a cluster sign-flip test and a cluster
    bootstrap, the per-row McNemar and bootstrap beside them (.p_rows, .diff_lo_rows,
    .diff_hi_rows). p_holm: Holm's adjustment over every comparison of the run."""
    out = {}
    wide = table.assign(motion=motion_clusters(table)).pivot_table(index=["tool", "goal", "motion"],
                                                                   columns="method", values="error_px")
    # a method that attempted no goal (e.g. outcome_gp from an unbabbled pose) has no column
    pairs = [(a, b) for a in ("plan", *cfg.eval.compare_also) if a in wide.columns for b in wide.columns if b != a]
    for a, b in pairs:
        for tool in [*dict.fromkeys(table.tool), "all"]:
            w = wide if tool == "all" else wide.loc[[tool]]
            w = w[[a, b]].dropna()
            if w.empty:
                continue
            for r in cfg.eval.headline_radii:
                pa, pb = (w[a] <= r).to_numpy(), (w[b] <= r).to_numpy()
                p, only_a, only_b = stats.mcnemar(pa, pb)
                lo, hi = stats.paired_bootstrap(pa, pb)
                k = f"eval.compare{'' if a == 'plan' else '_' + a}.{b}.{tool}.{stats.radius_name(r)}"
                out.update({f"{k}.diff": pa.mean() - pb.mean(), f"{k}.diff_lo": lo, f"{k}.diff_hi": hi,
                            f"{k}.p": p, f"{k}.only_plan": only_a, f"{k}.only_baseline": only_b})
                if tool == "all":
                    out.update({f"{k}.p_rows": p, f"{k}.diff_lo_rows": lo, f"{k}.diff_hi_rows": hi})
                    clusters = w.index.get_level_values("motion").to_numpy()
                    out[f"{k}.p"], out[f"{k}.diff_lo"], out[f"{k}.diff_hi"] = stats.cluster_paired(pa, pb, clusters)
    family = {k[:-len(".p")]: v for k, v in out.items() if k.endswith(".p")}
    out.update({f"{k}.p_holm": v for k, v in stats.holm(family).items()})
    return out


def cost_metrics(table: pd.DataFrame) -> dict:
    """Model rollout-steps and seconds per goal of every method (planning only: execution aside)."""
    out = {}
    for m, g in table.groupby("method"):
        out[f"eval.cost.{m}.rollout_steps_per_goal"] = float(g.rollout_steps.mean())
        out[f"eval.cost.{m}.seconds_per_goal"] = float(g.seconds.mean())
        out[f"eval.cost.{m}.sim_episodes_per_goal"] = float(g.sim_episodes.mean())
    return out


def summary_table(cfg, metrics: dict, methods_shown: list[str]) -> str:
    """Markdown: per tool, goals, success at the headline radii (with Wilson bounds) per method."""
    radii = [stats.radius_name(r) for r in cfg.eval.headline_radii]
    head = "| tool | goals | " + " | ".join(f"{m} {r}" for m in methods_shown for r in radii) + " | plan median px |"
    lines = [head, "|" + "---|" * (3 + len(methods_shown) * len(radii))]
    for tool in [*cfg.eval.tools, "all"]:
        cells = []
        for m in methods_shown:
            for r in radii:
                k = f"{metric_prefix(m)}.success.{tool}.{r}"
                cells.append(f"{100 * metrics[k]:.0f} % ({100 * metrics[k + '.lo']:.0f}-{100 * metrics[k + '.hi']:.0f})"
                             if k in metrics else "-")
        lines.append(f"| {tool} | {int(metrics[f'eval.goals.{tool}'])} | " + " | ".join(cells)
                     + f" | {metrics[f'eval.final_error_px.{tool}']:.2f} |")
    return "\n".join(lines) + "\n"


def chain_line(metrics: dict) -> str:
    """Where the planner loses the goal, over all goals: a line per link, its median error
    beside its trivial baseline's."""
    names = {"features": ("goal read off its features", "usual place"),
             "fidelity": ("own motion predicted", "object stays"),
             "consistency": ("plan predicted vs executed", "object stays")}
    lines = [f"  {text:<28} {metrics[f'eval.chain.{k}_px.all']:6.2f} px  ({base} "
             f"{metrics[f'eval.chain.{k}_baseline_px.all']:.2f})"
             for k, (text, base) in names.items() if f"eval.chain.{k}_px.all" in metrics]
    return "chain, median px over all goals:\n" + "\n".join(lines) + "\n" if lines else ""


def left_out_metrics(generated: dict, tools: list[str]) -> dict:
    """eval.left_out.<reason>.<tool | all>: the goal episodes generate passed over, and why
    (tba/sim/visibility.py REASONS), from its metrics."""
    out = {}
    for r in visibility.REASONS:
        per = {t: generated[f"generate.left_out.{r}.{t}"] for t in tools}
        out.update({f"eval.left_out.{r}.{t}": v for t, v in per.items()})
        out[f"eval.left_out.{r}.all"] = float(sum(per.values()))
    return out


def left_out_line(metrics: dict, tools: list[str]) -> str:
    """The episodes passed over for the goal sets, a line per reason, with its tools."""
    names = {"still": "moved too little", "start_outside": "started out of view", "end_outside": "ended out of view",
             "end_hidden": "ended hidden (arm, tool)"}
    lines = []
    for r, text in names.items():
        per = ", ".join(f"{t} {int(metrics[f'eval.left_out.{r}.{t}'])}" for t in tools
                        if metrics[f"eval.left_out.{r}.{t}"])
        lines.append(f"  {text:<26} {int(metrics[f'eval.left_out.{r}.all']):5d}" + (f"  ({per})" if per else ""))
    margin = metrics["eval.visible_margin_px"]
    view = f"in view by {margin:.2f} px" if margin >= 0 else "in view or not (eval.visible_margin_px < 0)"
    return f"episodes passed over for the goal sets ({view}):\n" + "\n".join(lines) + "\n"


def compact_table(cfg, metrics: dict, methods_shown: list[str], columns: int = 100) -> str:
    """What evaluate prints: per tool, the % of goals within each headline radius per method
    ("12/37": 12 % within 2 px, 37 % within 4 px), in blocks of methods each at most `columns` wide."""
    radii = [stats.radius_name(r) for r in cfg.eval.headline_radii]
    # each column as wide as its name or its widest cell ("100/100")
    width = {m: max(len(m), 3 * len(radii) + len(radii) - 1) for m in methods_shown}
    blocks, lead = [[]], 13  # "tool  goals  "

    for m in methods_shown:
        if blocks[-1] and lead + sum(width[k] + 1 for k in blocks[-1]) + width[m] > columns:
            blocks.append([])
        blocks[-1].append(m)

    def cell(m: str, tool: str) -> str:
        got = [metrics.get(f"{metric_prefix(m)}.success.{tool}.{r}") for r in radii]
        return "/".join("-" if v is None else f"{100 * v:.0f}" for v in got)

    def block(shown: list[str]) -> str:
        lines = [f"{'tool':<5} {'goals':>5}  " + " ".join(f"{m:>{width[m]}}" for m in shown)]
        for tool in [*cfg.eval.tools, "all"]:
            lines.append(f"{tool:<5} {int(metrics[f'eval.goals.{tool}']):>5}  "
                         + " ".join(f"{cell(m, tool):>{width[m]}}" for m in shown))
        return "\n".join(lines) + "\n"

    return "\n".join(block(b) for b in blocks)
