"""Stage `evaluate`: every generated motion executed in the simulator and scored
(docs/method.md, "Evaluation").

Runs or reuses `generate`, then executes each goal's motions (planner, random shooting at
each budget, nearest training motion, the goal's own motion replayed, no motion) with the
goal's tool, start pose and object start, and tries eval.oracle_candidates babbling-style
motions in the simulator itself on the first eval.oracle_goals_per_tool goals (the oracle).
The outcome is the object's true final position projected into the image, against the goal
episode's. Never the model's prediction.

Logs: success against radius with Wilson intervals per method and tool, median final error,
paired comparisons of the planner with each baseline (exact McNemar, paired bootstrap), what
the error comes from (attribution), cost per method, a per-goal table (tables/goals.csv) from
which every rate can be recomputed, Figs 17-23 and a Rerun recording of example goals.
"""

from __future__ import annotations

import hashlib
import time
from pathlib import Path
from typing import Optional

import numpy as np
import pandas as pd
import torch

from tba import artifacts, cache, recording, tracking
from tba.config import select
from tba.evaluation import figures as eval_figures
from tba.evaluation import chain, methods, stats
from tba.features import extractor as fx
from tba.model import fit, recognition
from tba.sim import execute
from tba.stages import babble as babble_stage
from tba.stages import features as features_stage
from tba.stages import generate as generate_stage
from tba.stages import runner
from tba.validate import validate

STAGE = "evaluate"
VERSION = 1
KEY = ["eval.radii", "eval.headline_radii", "eval.oracle_candidates", "eval.oracle_goals_per_tool",
       "eval.example_goals"]
CODE = ["tba.sim.execute", "tba.sim.physics", "tba.evaluation.stats", "tba.evaluation.methods",
        "tba.evaluation.chain", "tba.features.readout", "tba.stages.evaluate"]


def cache_key(cfg) -> str:
    return cache.key(STAGE, VERSION, select(cfg, KEY), [("generate", generate_stage.cache_key(cfg))], CODE)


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


# --------------------------------------------------------------------------- execution
def _execute_all(cfg, gen: "generate_stage.Generated") -> tuple[dict, dict, dict]:
    """(final px per method (G, 2), kept full outcomes {(tool, goal): run arrays} of the
    planner's example goals, oracle {final px (G, 2) NaN off its subset, seconds})."""
    a, e = gen.arrays, cfg.eval
    G = len(a["tool"])
    final = {m: np.full((G, 2), np.nan, np.float32) for m in gen.methods}
    final_image = {}
    kept = {}
    oracle = np.full((G, 2), np.nan, np.float32)
    oracle_seconds = np.full(G, np.nan)
    pool = execute.worker_pool(cfg, G * len(gen.methods) + len(cfg.eval.tools) * e.oracle_goals_per_tool
                               * e.oracle_candidates)
    try:
        for ti, t in enumerate(cfg.eval.tools):
            gc = gen.goal_cfgs[t]
            rows = np.flatnonzero(a["tool"] == t)
            jobs, where = [], []
            for m in gen.methods:
                for r in rows:
                    keep = m == "plan" and a["goal"][r] < e.example_goals
                    jobs.append(execute.Job(a["goal_joints"][r, 0], a[f"{m}.samples"][r], a["object_xy"][r], keep))
                    where.append((m, r))
            for (m, r), out in zip(where, execute.execute(gc, jobs, pool)):
                final[m][r] = out["final_px"]
                if m == "plan":
                    final_image[r] = out["final_image"]
                    if "images" in out:
                        kept[r] = out
            sub = rows[: e.oracle_goals_per_tool]
            if e.oracle_candidates and len(sub):
                oracle[sub], oracle_seconds[sub] = _oracle(cfg, gc, ti, a, sub, pool)
    finally:
        if pool is not None:
            pool.shutdown()
    return final, {"images": final_image, "kept": kept}, {"final_px": oracle, "seconds": oracle_seconds}


ORACLE = "oracle"
ORACLE_CODE = ["tba.sim.execute", "tba.sim.physics", "tba.sim.scene", "tba.sim.trajectory", "tba.evaluation.methods"]


def oracle_key(cfg, gc, tool_index: int, a: dict, sub: np.ndarray) -> str:
    """The oracle's result depends on the goals alone (their starts, goal positions and
    episodes), the scene and tool it runs in and its candidates: never on features, body or
    planner, so every extractor, body and planner setting scored on one goal set shares it."""
    goals = hashlib.sha256(b"".join(np.ascontiguousarray(x).tobytes() for x in (
        a["goal_joints"][sub, 0], a["object_xy"][sub], a["goal_px"][sub], a["episode"][sub]))).hexdigest()[:20]
    motions = select(cfg, ["babble.pose_low", "babble.pose_high", "babble.random_poses", "babble.samples",
                           "babble.sample_period_s"])  # what the candidates are drawn from
    payload = {"candidates": cfg.eval.oracle_candidates, "goal_seed": cfg.eval.goal_seed, "tool_index": tool_index,
               "goals": goals, "candidate_babble": motions, "world": babble_stage.cache_payload(gc)}
    return cache.key(ORACLE, 1, payload, code=ORACLE_CODE)


def _oracle(cfg, gc, tool_index: int, a: dict, sub: np.ndarray, pool) -> tuple[np.ndarray, np.ndarray]:
    """((S, 2) the best of eval.oracle_candidates babbling-style motions per goal of `sub`,
    tried in the simulator itself; (S,) seconds per goal), computed once per goal set."""
    e = cfg.eval
    entry = cache.entry(cfg.paths.cache, ORACLE, oracle_key(cfg, gc, tool_index, a, sub))
    path = entry / "oracle.npz"
    with runner.entry_lock(entry):
        if path.exists():
            got, _ = artifacts.load_arrays(path, "oracle result")
            return got["final_px"], got["seconds"]
        t0 = time.perf_counter()
        seeds = generate_stage.candidate_seeds(cfg, tool_index, a["episode"][sub])
        jobs = [execute.Job(a["goal_joints"][r, 0], s, a["object_xy"][r])
                for r, seed in zip(sub, seeds)
                for s in methods.babbling_motions(cfg.babble, a["goal_joints"][r, 0], e.oracle_candidates,
                                                  np.random.default_rng(seed))]
        outs = execute.execute(gc, jobs, pool)
        px = np.array([o["final_px"] for o in outs]).reshape(len(sub), e.oracle_candidates, 2)
        err = np.linalg.norm(px - a["goal_px"][sub, None], axis=-1)  # (S, N)
        best = px[np.arange(len(sub)), err.argmin(1)].astype(np.float32)
        seconds = np.full(len(sub), (time.perf_counter() - t0) / len(sub))
        artifacts.save_arrays(path, {"final_px": best, "seconds": seconds}, {"tool": gc.tool.name})
        return best, seconds


# --------------------------------------------------------------------------- scoring
def goal_table(cfg, gen, final: dict, oracle: dict, cm_per_px: float) -> pd.DataFrame:
    """One row per (goal, method): everything a report needs to recompute every rate."""
    a = gen.arrays
    set_name = goal_set(cfg)
    frames = []
    for m in [*gen.methods, "oracle"]:
        px = oracle["final_px"] if m == "oracle" else final[m]
        ok = np.isfinite(px[:, 0])
        err = np.linalg.norm(px - a["goal_px"], axis=-1)
        frames.append(pd.DataFrame({
            "tool": a["tool"], "goal_set": set_name, "goal": a["goal"], "episode": a["episode"], "pose": a["pose"],
            "method": m,
            "start_u": a["start_px"][:, 0], "start_v": a["start_px"][:, 1],
            "goal_u": a["goal_px"][:, 0], "goal_v": a["goal_px"][:, 1],
            "achieved_u": px[:, 0], "achieved_v": px[:, 1],
            "error_px": err, "error_cm": err * cm_per_px,
            "start_x_cm": 100 * a["object_xy"][:, 0], "start_y_cm": 100 * a["object_xy"][:, 1],
            "goal_x_cm": 100 * a["goal_pos"][:, 0], "goal_y_cm": 100 * a["goal_pos"][:, 1],
            "goal_shift_px": np.linalg.norm(a["goal_px"] - a["start_px"], axis=-1),
            "planning_loss": a[f"{m}.loss"] if m != "oracle" else np.nan,
            "rollout_steps": a[f"{m}.steps"] if m != "oracle" else 0,
            "seconds": a[f"{m}.seconds"] if m != "oracle" else oracle["seconds"],
            "sim_episodes": 1 if m != "oracle" else cfg.eval.oracle_candidates,
        })[ok])
    return pd.concat(frames, ignore_index=True)


def distance_to_trained_cm(cfg, xy: np.ndarray) -> np.ndarray:
    """(G,) how far each object start lies outside the training babbling's starts (a box
    scene.object.pos +- babble.object_spread), in cm; 0 inside it."""
    centre, half = np.array(cfg.scene.object.pos[:2], float), np.array(cfg.babble.object_spread, float)
    outside = np.maximum(np.abs(np.asarray(xy, float) - centre) - half, 0.0)  # (G, 2)
    return 100 * np.linalg.norm(outside, axis=1)


def motion_clusters(table: pd.DataFrame) -> np.ndarray:
    """(rows,) one id per goal episode's motion: episode i of a pose has the same arm motion
    and object start for every tool (its seed does not involve the tool), so its rows share
    the id; the object start, drawn per (pose, i), identifies it."""
    keys = table[["pose", "start_x_cm", "start_y_cm"]].to_numpy(float)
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
    eval.compare.<baseline>.<tool>.r<R>.{diff, diff_lo, diff_hi, p, p_holm, only_plan, only_baseline}.

    Per tool the goals are independent episodes: exact McNemar, paired bootstrap. Over all
    tools ("all") an episode recurs once per tool: a cluster sign-flip test and a cluster
    bootstrap, the per-row McNemar and bootstrap beside them (.p_rows, .diff_lo_rows,
    .diff_hi_rows). p_holm: Holm's adjustment over every comparison of the run."""
    out = {}
    wide = table.assign(motion=motion_clusters(table)).pivot_table(index=["tool", "goal", "motion"],
                                                                   columns="method", values="error_px")
    for b in (m for m in wide.columns if m != "plan"):
        for tool in [*dict.fromkeys(table.tool), "all"]:
            w = wide if tool == "all" else wide.loc[[tool]]
            w = w[["plan", b]].dropna()
            if w.empty:
                continue
            for r in cfg.eval.headline_radii:
                pa, pb = (w["plan"] <= r).to_numpy(), (w[b] <= r).to_numpy()
                p, only_a, only_b = stats.mcnemar(pa, pb)
                lo, hi = stats.paired_bootstrap(pa, pb)
                k = f"eval.compare.{b}.{tool}.{stats.radius_name(r)}"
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


def attribution(cfg, gen, final_images: dict) -> tuple[dict, dict]:
    """Where the planner's error comes from, on the same goals, per tool: the extractor's
    reconstruction of the goal image (beside the mean goal image's), the model's closed-loop
    prediction of the goal episode's own motion (Cs(0) and PB recognised on it), the planning
    loss reached, and the predicted final features against the executed final frame's; the
    feature errors beside the mean goal's features (what a model that knows nothing reaches)."""
    a, tr = gen.arrays, gen.tools
    ex, model, m = tr.body.features.extractor, tr.model, cfg.mtrnn
    F = ex.n_features
    goal_img = a["goal_image"].astype(np.float32) / 255.0
    recon = ((fx.reconstruct(ex, a["goal_image"]) - goal_img) ** 2).mean((1, 2))
    mean_img = ((goal_img - goal_img.mean(0)) ** 2).mean((1, 2))
    x = torch.from_numpy(a["goal_teacher"])
    feedback = fit.training_feedback(m, model.sizes)
    r = recognition.recognise(model, x, m.recognition_epochs, m.pb_lr, feedback, label="evaluate: goals' own motion")
    with torch.no_grad():
        own = model(x, r.cs0, r.pb, 1.0)[:, -1, :F].numpy()
    own_final = ((own - a["goal_features"]) ** 2).mean(1)
    executed = fx.extract(ex, np.stack([final_images[i] for i in range(len(a["tool"]))]))
    pred_vs_exec = ((a["plan.prediction"][:, -1, :F] - executed) ** 2).mean(1)
    goal_vs_exec = ((a["goal_features"] - executed) ** 2).mean(1)
    # the feature-space answer that knows nothing of the motion: the mean goal's features
    mean_features = ((a["goal_features"] - a["goal_features"].mean(0)) ** 2).mean(1)
    per_goal = {"goal_recon_mse": recon, "goal_mean_image_mse": mean_img, "own_motion_final_mse": own_final,
                "goal_mean_features_mse": mean_features,
                "plan_loss": a["plan.loss"], "predicted_vs_executed_mse": pred_vs_exec,
                "goal_vs_executed_mse": goal_vs_exec}
    out = {"eval.attr.own_motion_fit_mse": fit.mse(model, x, r.cs0, r.pb, feedback)}
    for tool in [*dict.fromkeys(a["tool"]), "all"]:
        sel = np.ones(len(a["tool"]), bool) if tool == "all" else a["tool"] == tool
        for k, v in per_goal.items():
            out[f"eval.attr.{k}.{tool}"] = float(np.median(v[sel]))
    return out, per_goal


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


def mean_training_features(tr) -> np.ndarray:
    """(T, F) the mean training sequence's features: each step's mean over the PB training rows."""
    ex = tr.body.features.extractor
    train = tr.role == "train"
    feats = [fx.extract(ex, tr.data[str(t)].arrays["images"][tr.seq[train & (tr.tool == t)]])
             for t in dict.fromkeys(tr.tool[train])]
    return np.concatenate(feats).mean(0)


def chain_line(metrics: dict) -> str:
    """Where the planner loses the goal, over all goals: each link's median error beside its baseline's."""
    names = {"features": "goal read off its features (usual place)",
             "fidelity": "own motion predicted (object stays)", "consistency": "plan predicted vs executed (stays)"}
    cells = [f"{text} {metrics[f'eval.chain.{k}_px.all']:.2f} px ({metrics[f'eval.chain.{k}_baseline_px.all']:.2f})"
             for k, text in names.items() if f"eval.chain.{k}_px.all" in metrics]
    return "chain, medians: " + "; ".join(cells) + "\n"


# --------------------------------------------------------------------------- figures and recording
def _figures(st: runner.Stage, cfg, gen, curves: pd.DataFrame, outcomes: dict) -> None:
    a, ex = gen.arrays, gen.tools.body.features.extractor
    F = ex.n_features
    untrained = goal_set(cfg) != "trained"
    eval_figures.success_vs_radius(st.output("figures", "fig17_success_vs_radius.png"), curves, list(cfg.eval.tools),
                                   f"success vs radius ({goal_set(cfg)}; planner solid with Wilson 95 % band)")
    for t in cfg.eval.tools:
        rows = [r for r in np.flatnonzero(a["tool"] == t) if r in outcomes["kept"]]
        if not rows:
            continue
        name = f"fig22_untrained_start_{t}.png" if untrained else f"fig18_21_filmstrip_{t}.png"
        eval_figures.filmstrip(st.output("figures", name), a["goal_image"][rows],
                               fx.decode(ex, a["plan.prediction"][rows][..., :F]),
                               np.stack([outcomes["kept"][r]["images"] for r in rows]), cfg.babble.sample_period_s,
                               f"tool {t}: the planner's predicted frames against the executed ones")
    dist = np.sqrt(((a["plan.samples"] - trained_nearest(a["plan.samples"], gen)) ** 2).mean((1, 2)))
    examples = [{"label": f"{a['tool'][r]} goal {a['goal'][r]}", "planned": a["plan.samples"][r],
                 "nearest": trained_nearest(a["plan.samples"][r:r + 1], gen)[0]}
                for r in sorted(outcomes["kept"])[: 2 * cfg.eval.example_goals]]
    eval_figures.trajectories(st.output("figures", "fig23_trajectories.png"), examples, dist,
                              [j.name for j in cfg.scene.arm.joints if j.moving], cfg.babble.sample_period_s)
    st.metrics["eval.trajectory_distance_rad.median"] = float(np.median(dist))


def trained_nearest(samples: np.ndarray, gen) -> np.ndarray:
    """(B, T, J): for each generated joint trajectory, the nearest training trajectory (RMS)."""
    train = generate_stage.training_joints(gen.tools)  # (M, T, J)
    d = ((samples[:, None] - train[None]) ** 2).mean((2, 3))  # (B, M)
    return train[d.argmin(1)]


def record(path: Path, cfg, gen, outcomes: dict, run_id: str) -> Path:
    """Example goals: goal image, the planned prediction against the executed frames, planned
    against executed joints, and the arm, tool and object in 3-D over time."""
    import rerun as rr

    from tba import figures

    a, ex = gen.arrays, gen.tools.body.features.extractor
    F = ex.n_features
    names = [j.name for j in cfg.scene.arm.joints if j.moving]
    rec = recording.open_recording(path, run_id, "evaluate")
    try:
        frame = 0
        for t in cfg.eval.tools:
            model, data, pose = recording.scene_poser(gen.goal_cfgs[t])
            recording.log_geoms(rec, model, data, root=f"{t}/scene", static=True)
            for r in (r for r in sorted(outcomes["kept"]) if a["tool"][r] == t):
                out = outcomes["kept"][r]
                predicted = fx.decode(ex, a["plan.prediction"][r, :, :F])
                T = out["images"].shape[0]
                for k in range(T):
                    rec.set_time("frame", sequence=frame)
                    frame += 1
                    if k == 0:
                        rec.log("log", rr.TextLog(f"tool {t} goal {a['goal'][r]} (episode {a['episode'][r]})"))
                    rec.log(f"{t}/goal", rr.Image(a["goal_image"][r]))
                    rec.log(f"{t}/executed", rr.Image(out["images"][k]))
                    if k > 0:
                        rec.log(f"{t}/predicted", rr.Image(figures.to_uint8(predicted[k - 1])))
                    for j, name in enumerate(names):
                        rec.log(f"{t}/joints/{name}/planned", rr.Scalars(float(a["plan.samples"][r, k, j])))
                        rec.log(f"{t}/joints/{name}/executed", rr.Scalars(float(out["joints"][k, j])))
                    pose(out["joints"][k], out["object_pos"][k], out["object_quat"][k])
                    recording.log_geoms(rec, model, data, root=f"{t}/scene")
                    rec.log(f"{t}/scene/goal_object", rr.Points3D([a["goal_pos"][r]], radii=0.01))
    finally:
        recording.close_recording(rec)
    return path


# --------------------------------------------------------------------------- the stage
def _evaluate(cfg, st: runner.Stage, gen) -> None:
    scale = babble_stage.view(cfg)["babble.cm_per_px"]
    final, outcomes, oracle = _execute_all(cfg, gen)
    table = goal_table(cfg, gen, final, oracle, scale)
    metrics, curves = success_metrics(cfg, table)
    metrics.update(paired_metrics(cfg, table))
    metrics.update(cost_metrics(table))
    attr, per_goal = attribution(cfg, gen, outcomes["images"])
    metrics.update(attr)
    metrics["eval.cm_per_px"] = scale
    outside = distance_to_trained_cm(cfg, gen.arrays["object_xy"])
    metrics["eval.start_outside_trained_cm.min"] = float(outside.min())
    metrics["eval.start_outside_trained_cm.median"] = float(np.median(outside))
    reader, usual = features_stage.pixel_readout(cfg, gen.tools.body.features)
    pos, own = chain.positions(reader, gen.tools.model, gen.arrays, cfg.mtrnn.recognition_epochs, cfg.mtrnn.pb_lr)
    per_goal.update(chain.columns(pos, usual, gen.arrays["start_px"], gen.arrays["goal_px"], final["plan"]))
    per_goal.update(chain.feature_columns(own, gen.arrays["goal_teacher"], mean_training_features(gen.tools)))
    for k, v in per_goal.items():  # the per-goal attribution and chain beside the planner's rows
        table.loc[table.method == "plan", k] = v
    metrics.update(chain.metrics(table[table.method == "plan"]))
    st.metrics = metrics
    _figures(st, cfg, gen, curves, outcomes)
    shown = ["plan", *(["paper"] if "paper" in gen.methods else []), "none",
             *(methods.shoot_name(b) for b in cfg.eval.shoot_budgets), "nearest", "oracle", "replay"]
    artifacts.write_text(st.output("tables", "success.md"), summary_table(cfg, st.metrics, shown))
    artifacts.write_text(st.output("tables", "goals.csv"), table.to_csv(index=False))
    artifacts.write_text(st.output("tables", "curves.csv"), curves.to_csv(index=False))
    record(st.output("recordings", "evaluate.rrd"), cfg, gen, outcomes, st.run.run_id)
    st.save_metrics(st.metrics)
    artifacts.write_text(st.main, "done\n")


def run(cfg, quiet: bool = False, parent: Optional[str] = None):
    validate(cfg)
    key = cache_key(cfg)
    with runner.begin(cfg, STAGE, key, "evaluated.txt", run_name="evaluate", parent=parent) as st:
        tracking.set_tag(st.run, "tba.goal_set", goal_set(cfg))
        gen = generate_stage.run(cfg, quiet=True, parent=st.run.run_id)
        if not st.hit:
            _evaluate(cfg, st, gen)
        st.publish()
    if not quiet:
        table = (st.outputs / "tables" / "success.md").read_text()
        m = st.metrics
        print(runner.summary(st, f"evaluate: {int(m['eval.goals.all'])} goals ({goal_set(cfg)}), "
                                 f"{cfg.features.kind.value} features; success within R px of the goal's object "
                                 f"position (Wilson 95 %), 1 px = {m['eval.cm_per_px']:.2f} cm\n" + table.rstrip()
                                 + "\n" + chain_line(m).rstrip(),
                             {"goals": st.outputs / "tables" / "goals.csv",
                              "figure": st.outputs / "figures" / "fig17_success_vs_radius.png",
                              "recording": st.outputs / "recordings" / "evaluate.rrd"}))
    return st
