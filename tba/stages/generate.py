"""Stage `generate`: motions from goal images (docs/method.md, "Generation").

For every tool of eval.tools, a goal set (tba/sim/goals.py: episodes babbled with
eval.goal_seed whose object moved) and, per goal, the motions the evaluate stage executes:

- plan: the goal-image planner (tba/model/plan.py), every weight fixed: BPTT on Cs(0) and PB
  through the closed loop from the goal episode's first frame, so that the final predicted
  features match the goal image's. Restarts start from the Cs(0) of the plan.restarts
  training motions whose final frames look most like the goal (same start pose where there
  is one) and the tool's PB (its training centroid; recognised for other tools).
- shoot / shootNx: random shooting, babbling-style motions predicted by the model
  (`plan.follow`), the best kept, at eval.shoot_budgets times the planner's rollout-steps;
- nearest: the training motion whose final image features are nearest the goal's;
- replay and none: the goal's own recorded motion, and staying at the start pose.

With `goal_image=PATH` it plans one motion for a goal image the user supplies instead, from
the tool's first initial pose, and writes it (tables/planned_motion.csv).
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path
from typing import Optional

import numpy as np
import torch

from tba import artifacts, cache, figures, tracking
from tba.artifacts import load_arrays
from tba.config import ConfigError, PlanSpace, select
from tba.evaluation import goal_image as goal_image_io
from tba.evaluation import methods
from tba.features import extractor as fx
from tba.model import plan as planner
from tba.model import fit, recognition, teacher
from tba.sim import babble as sim_babble
from tba.sim import goals
from tba.stages import babble as babble_stage
from tba.stages import features as features_stage
from tba.stages import runner
from tba.stages import tools as tools_stage
from tba.validate import validate

STAGE = "generate"
VERSION = 1
FORMAT = "tba.generate"
KEY = ["plan", "eval.goal_seed", "eval.goals_per_tool", "eval.min_displacement_px", "eval.object_offset",
       "eval.object_spread", "eval.initial_poses", "eval.tools", "eval.shoot_budgets"]
CODE = ["tba.model.plan", "tba.sim.goals", "tba.evaluation.methods", "tba.model.recognition", "tba.model.teacher",
        "tba.stages.generate"]


@dataclass
class Generated:
    arrays: dict  # per goal row: tool, goal meta, each method's joint samples, loss, steps, seconds
    methods: list[str]
    path: Path
    cache_key: str
    cache_hit: bool
    run_id: Optional[str]
    metrics: dict
    tools: "tools_stage.ToolsResult"
    goal_cfgs: dict  # tool -> the babbling config of its goal episodes


def device() -> torch.device:
    return torch.device("cuda" if torch.cuda.is_available() else "cpu")


def method_names(cfg) -> list[str]:
    """plan (plan.space's planner), the paper's planner beside a motion planner, the baselines."""
    paper = ["paper"] if cfg.plan.space == PlanSpace.motion else []
    return ["plan", *paper, *(methods.shoot_name(m) for m in cfg.eval.shoot_budgets), "nearest", "replay", "none"]


def tool_cfgs(cfg) -> dict:
    return {t: features_stage.tool_cfg(cfg, t, "eval.tools") for t in cfg.eval.tools}


def goal_cfg(cfg, arrays: dict):
    """The babbling config that made a goal set's episodes (their count per pose)."""
    poses = len(cfg.eval.initial_poses) or len(cfg.babble.initial_poses)
    return goals.goal_config(cfg, len(arrays["joints"]) // poses)


def cache_key(cfg) -> str:
    data = [(t, babble_stage.cache_key(goals.goal_config(c, 1))) for t, c in tool_cfgs(cfg).items()]
    return cache.key(STAGE, VERSION, select(cfg, KEY), [("tools", tools_stage.cache_key(cfg))] + data, CODE)


# --------------------------------------------------------------------------- what the model knows
@dataclass
class Known:
    """The training motions and each tool's PB, as planning uses them."""

    first_joints: np.ndarray  # (M, J) start pose of each training row
    final_features: np.ndarray  # (M, F) its last frame's features
    joints: np.ndarray  # (M, T, J) its recorded joints (rad)
    cs0: np.ndarray  # (M, slow)
    motion: np.ndarray  # (M,) its motion (babbling index: rows of several tools share one)
    pb: dict  # tool -> (pb,) PB a goal of that tool starts from (its centroid)
    pb_by_motion: dict  # tool -> {motion: (pb,)} the PB that tool's sequence of that motion has
    prior: planner.Prior  # where training left Cs(0) and PB


def training_rows(tr: "tools_stage.ToolsResult") -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(row indices, recorded joints (M, T, J), final frames (M, H, W)) of the PB training rows."""
    train = np.flatnonzero(tr.role == "train")
    pick = lambda k, i: tr.data[str(tr.tool[i])].arrays[k][int(tr.seq[i])]  # noqa: E731
    return train, np.stack([pick("joints", i) for i in train]), np.stack([pick("images", i)[-1] for i in train])


def training_joints(tr: "tools_stage.ToolsResult") -> np.ndarray:
    return training_rows(tr)[1]


def known(cfg, tr: "tools_stage.ToolsResult", parent: Optional[str], names: list[str]) -> Known:
    ex = tr.body.features.extractor
    train, joints, finals = training_rows(tr)
    final_features = fx.extract(ex, finals)
    pb, by_motion = {}, {}
    for t in dict.fromkeys(tr.tool):  # a trained tool's PB training centroid, an unseen one's recognised centroid
        rows = tr.tool == t
        trained = rows & (tr.role == "train")
        use = trained if trained.any() else rows
        pb[t] = tr.pb[use].mean(0)
        by_motion[t] = {int(k): v for k, v in zip(tr.seq[use], tr.pb[use])}
    new = [t for t in names if t not in pb]
    if new:
        pb.update(recognise_tools(cfg, tr, new, parent))
    prior = planner.Prior.of(torch.from_numpy(tr.cs0[train]).float(), torch.from_numpy(tr.pb[train]).float(),
                             cfg.plan.prior)
    return Known(joints[:, 0], final_features, joints, tr.cs0[train], tr.seq[train], pb, by_motion, prior)


def recognise_tools(cfg, tr: "tools_stage.ToolsResult", names: list[str], parent: Optional[str]) -> dict:
    """PB of tools the tools stage never saw (a user's own YAML tool): recognised, like an
    unseen tool, on its babbling with the training seed, every weight fixed; each sequence
    keeps its motion's Cs(0) from the trained tools where it has one."""
    m, ex = cfg.mtrnn, tr.body.features.extractor
    motion_cs0 = {int(s): c for s, c, r in zip(tr.seq, tr.cs0, tr.role) if r == "train"}
    data = features_stage.load_data(cfg, names, parent, "eval.tools")
    out = {}
    for t in names:
        seqs = np.array([s for s in range(len(data[t].arrays["joints"])) if s in motion_cs0], np.int64)
        if not len(seqs):
            raise ConfigError(f"tool '{t}' shares no babbling motion with the trained tools: its PB cannot be "
                              f"recognised with their Cs(0)")
        x = teacher.make(ex, data[t].arrays, seqs)
        cs0 = torch.from_numpy(np.stack([motion_cs0[int(s)] for s in seqs]))
        r = recognition.recognise(tr.model, x, m.recognition_epochs, m.pb_lr, fit.training_feedback(m, tr.model.sizes),
                                  cs0=cs0,
                                  label=f"generate: PB of {t}")
        out[t] = r.pb.numpy().mean(0)
    return out


# --------------------------------------------------------------------------- planning
def nearest_training(kn: Known, goal_f: np.ndarray, start_joints: np.ndarray, k: int = 1) -> np.ndarray:
    """(B, k) the training rows whose final features are nearest each goal's, among those that
    start where the goal does (within 0.01 rad) when any do."""
    same_pose = np.abs(start_joints[:, None, :] - kn.first_joints[None, :, :]).max(-1) < 1e-2  # (B, M)
    return methods.nearest(kn.final_features, goal_f, k, same_pose)


def distinct_motions(kn: Known, ranked: np.ndarray, k: int) -> np.ndarray:
    """(B, k) of each goal's ranked training rows (B, M), the first row of each of its k first
    distinct motions (several tools' rows share a motion, and so its Cs(0)); repeated at the
    end when there are fewer than k."""
    out = np.empty((len(ranked), k), np.int64)
    for g, rows in enumerate(ranked):
        _, first = np.unique(kn.motion[rows], return_index=True)
        pick = rows[np.sort(first)][:k]
        out[g] = np.concatenate([pick, np.repeat(pick[-1:], k - len(pick))])
    return out


def restart_points(kn: Known, tool: str, goal_f: np.ndarray, start_joints: np.ndarray,
                   k: int) -> tuple[np.ndarray, np.ndarray]:
    """Each goal's k restarts: (cs0 (k, B, slow), pb (k, B, pb)). Restart i starts from the i-th
    nearest distinct training motion's Cs(0) and from the PB the goal's tool has on that motion
    where it has one (else the tool's centroid): distinct motions, spread over the tool's PB."""
    rows = distinct_motions(kn, nearest_training(kn, goal_f, start_joints, len(kn.motion)), k)  # (B, k)
    own = kn.pb_by_motion.get(tool, {})
    pb = np.stack([[own.get(int(kn.motion[r]), kn.pb[tool]) for r in g] for g in rows])  # (B, k, pb)
    return kn.cs0[rows.T], pb.transpose(1, 0, 2)


def plan_goals(cfg, model, kn: Known, tool: str, x0: np.ndarray, goal_f: np.ndarray, start_joints: np.ndarray):
    """Plan every goal of one tool in batches of plan.batch: (samples (B, T, J) rad, loss, restart,
    prediction (B, T - 1, io), cs0, pb, rollout-steps per goal, seconds per goal)."""
    p, dev = cfg.plan, device()
    T, J = cfg.babble.samples, start_joints.shape[1]
    model = model.to(dev)
    cs0_all, pb_all = restart_points(kn, tool, goal_f, start_joints, p.restarts)  # (K, B, .)
    out = {k: [] for k in ("samples", "loss", "restart", "prediction", "cs0", "pb")}
    seconds, steps = [], 0
    jr = joint_range(cfg)
    prior = kn.prior if p.prior > 0 else None
    for s in range(0, len(x0), p.batch):
        b = slice(s, s + p.batch)
        n = len(x0[b])
        cs0_init = torch.from_numpy(cs0_all[:, b]).float()  # (K, n, slow)
        pb_init = torch.from_numpy(pb_all[:, b]).float()  # (K, n, pb)
        t0 = time.perf_counter()
        r = planner.plan(model, torch.from_numpy(x0[b]).to(dev), torch.from_numpy(goal_f[b]).to(dev), T - 1,
                         p.iterations, p.lr, cs0_init, pb_init, p.loss_steps, tuple(p.optimise), prior)
        seconds += [(time.perf_counter() - t0) / n] * n
        steps = r.rollout_steps
        pred = r.prediction.cpu().numpy()
        q = teacher.joint_angles(pred[:, :, -J:], jr)  # (n, T - 1, J) joints of frames 1 .. T-1
        out["samples"].append(np.concatenate([start_joints[b, None], q], 1))
        for k, v in (("loss", r.loss), ("restart", r.restart), ("prediction", r.prediction), ("cs0", r.cs0),
                     ("pb", r.pb)):
            out[k].append(v.cpu().numpy())
    model.cpu()
    return {k: np.concatenate(v) for k, v in out.items()}, steps, np.array(seconds)


def plan_motions(cfg, model, kn: Known, tool: str, x0: np.ndarray, goal_f: np.ndarray, start_joints: np.ndarray,
                 seeds: np.ndarray):
    """The motion planner (tba/model/plan.py `cem`) on every goal of one tool, in batches of
    plan.batch: the forward model with the tool's PB and the nearest training motion's Cs(0).
    Returns what plan_goals does."""
    p, bab, dev, jr = cfg.plan, cfg.babble, device(), joint_range(cfg)
    box = [np.broadcast_to(np.array(v, float), (bab.random_poses, len(v))) for v in (bab.pose_low, bab.pose_high)]
    model = model.to(dev)
    near = nearest_training(kn, goal_f, start_joints)[:, 0]
    out = {k: [] for k in ("samples", "loss", "restart", "prediction", "cs0", "pb")}
    seconds, steps = [], 0
    for s in range(0, len(x0), p.batch):
        b = slice(s, s + p.batch)
        n = len(x0[b])
        initial = np.repeat(start_joints[b], p.candidates, 0)  # (n N, J): each candidate's goal's start pose
        motions = lambda poses: teacher.normalise_joints(methods.through_poses(bab, initial, poses), jr)  # noqa: E731
        start, cs0 = torch.from_numpy(x0[b]).to(dev), torch.from_numpy(kn.cs0[near[b]]).float().to(dev)
        pb = torch.from_numpy(np.repeat(kn.pb[tool][None], n, 0)).float().to(dev)
        t0 = time.perf_counter()
        poses, loss, steps = planner.cem(model, start, torch.from_numpy(goal_f[b]).to(dev), motions, *box, cs0, pb,
                                         p.candidates, p.cem_iterations, min(p.elite, p.candidates),
                                         np.random.default_rng([*map(int, seeds[s]), 11]), p.loss_steps)
        samples = methods.through_poses(bab, start_joints[b], poses)  # (n, T, J) rad
        with torch.no_grad():
            pred = planner.follow(model, start, torch.from_numpy(teacher.normalise_joints(samples, jr)).to(dev), cs0, pb)
        seconds += [(time.perf_counter() - t0) / n] * n
        for k, v in (("samples", samples), ("loss", loss), ("restart", np.zeros(n, np.int64)),
                     ("prediction", pred.cpu().numpy()), ("cs0", cs0.cpu().numpy()), ("pb", pb.cpu().numpy())):
            out[k].append(np.asarray(v))
    model.cpu()
    return {k: np.concatenate(v) for k, v in out.items()}, steps, np.array(seconds)


def joint_range(cfg) -> np.ndarray:
    return np.array([list(j.range) for j in cfg.scene.arm.joints if j.moving], np.float32)


def shoot_goals(cfg, model, kn: Known, tool: str, x0: np.ndarray, goal_f: np.ndarray, start_joints: np.ndarray,
                candidates: int, seeds: np.ndarray):
    """Random shooting: `candidates` babbling-style motions per goal predicted by the model with
    the tool's PB and the nearest training motion's Cs(0); the best by predicted final features.
    Returns (samples (B, T, J), loss (B,), seconds per goal (B,))."""
    dev, jr = device(), joint_range(cfg)
    model = model.to(dev)
    near = nearest_training(kn, goal_f, start_joints)[:, 0]
    samples, losses, seconds = [], [], []
    for g in range(len(x0)):
        t0 = time.perf_counter()
        motions = methods.babbling_motions(cfg.babble, start_joints[g], candidates, np.random.default_rng(seeds[g]))
        q = torch.from_numpy(teacher.normalise_joints(motions, jr)).to(dev)[None]  # (1, N, T, J)
        best, loss = planner.shoot(model, torch.from_numpy(x0[g:g + 1]).to(dev), torch.from_numpy(goal_f[g:g + 1]).to(dev),
                                   q, torch.from_numpy(kn.cs0[near[g:g + 1]]).float().to(dev),
                                   torch.from_numpy(kn.pb[tool][None]).float().to(dev), cfg.plan.loss_steps)
        samples.append(motions[int(best[0])])
        losses.append(float(loss[0]))
        seconds.append(time.perf_counter() - t0)
    model.cpu()
    return np.stack(samples), np.array(losses), np.array(seconds)


def candidate_seeds(cfg, tool_index: int, episodes: np.ndarray) -> np.ndarray:
    """One generator seed per goal for its babbling-style candidates (shooting and oracle)."""
    return np.array([[cfg.eval.goal_seed, 7, tool_index, int(e)] for e in episodes])


def _tool_goals(tc, parent: Optional[str]) -> tuple[dict, np.ndarray, object]:
    arrays, idx = goals.goal_episodes(tc, lambda c: babble_stage.run(c, quiet=True, parent=parent).arrays)
    return arrays, idx, goal_cfg(tc, arrays)


def _generate(cfg, tr: "tools_stage.ToolsResult", kn: Known, parent: Optional[str]) -> tuple[dict, dict, dict]:
    ex, model = tr.body.features.extractor, tr.model
    F = ex.n_features
    rows: dict[str, list] = {}
    metrics, gcfgs = {}, {}
    for ti, (t, tc) in enumerate(tool_cfgs(cfg).items()):
        arrays, idx, gc = _tool_goals(tc, parent)
        gcfgs[t] = gc
        x = teacher.make(ex, arrays, idx).numpy()  # (B, T, io)
        x0, goal_f = x[:, 0], x[:, -1, :F]
        start_joints = arrays["joints"][idx, 0]
        starts = sim_babble.plan(gc)[2][idx]  # (B, 2) drawn object starts
        seeds = candidate_seeds(cfg, ti, idx)
        planned, steps, sec = plan_goals(cfg, model, kn, t, x0, goal_f, start_joints)
        B = len(idx)
        paper = {}
        if cfg.plan.space == PlanSpace.motion:  # the paper's planner beside it, as method `paper`
            paper = {"paper.samples": planned["samples"], "paper.loss": planned["loss"],
                     "paper.steps": np.full(B, steps), "paper.seconds": sec, "paper.prediction": planned["prediction"]}
            planned, steps, sec = plan_motions(cfg, model, kn, t, x0, goal_f, start_joints, seeds)
        row = {"tool": np.array([t] * B), "goal": np.arange(B), "episode": idx, "pose": arrays["pose_index"][idx],
               "object_xy": starts.astype(np.float32), "start_px": arrays["object_px"][idx, 0],
               "goal_px": arrays["object_px"][idx, -1], "goal_pos": arrays["object_pos"][idx, -1],
               "start_image": arrays["images"][idx, 0], "goal_image": arrays["images"][idx, -1],
               "goal_joints": arrays["joints"][idx], "goal_features": goal_f, "start_frame": x0,
               "goal_teacher": x, "tool_pb": np.repeat(kn.pb[t][None], B, 0).astype(np.float32),
               "plan.samples": planned["samples"], "plan.loss": planned["loss"], "plan.steps": np.full(B, steps),
               "plan.seconds": sec, "plan.restart": planned["restart"], "plan.prediction": planned["prediction"],
               "plan.cs0": planned["cs0"], "plan.pb": planned["pb"], **paper}
        for mult in cfg.eval.shoot_budgets:
            name = methods.shoot_name(mult)
            n = max(1, mult * steps // (cfg.babble.samples - 1))
            s, loss, sec = shoot_goals(cfg, model, kn, t, x0, goal_f, start_joints, n, seeds)
            row.update({f"{name}.samples": s, f"{name}.loss": loss, f"{name}.steps": np.full(B, n * (cfg.babble.samples - 1)),
                        f"{name}.seconds": sec})
        t0 = time.perf_counter()
        near = nearest_training(kn, goal_f, start_joints)[:, 0]
        row.update({"nearest.samples": kn.joints[near], "nearest.row": near,
                    "nearest.loss": ((kn.final_features[near] - goal_f) ** 2).mean(1),
                    "nearest.steps": np.zeros(B, np.int64), "nearest.seconds": np.full(B, (time.perf_counter() - t0) / B)})
        still = np.repeat(start_joints[:, None], cfg.babble.samples, 1)
        for name, s in (("replay", arrays["joints"][idx]), ("none", still)):
            row.update({f"{name}.samples": s, f"{name}.loss": np.full(B, np.nan), f"{name}.steps": np.zeros(B, np.int64),
                        f"{name}.seconds": np.zeros(B)})
        for k, v in row.items():
            rows.setdefault(k, []).append(np.asarray(v))
        print(f"  generate {t}: {B} goals planned ({planned['loss'].mean():.5f} mean planning loss) and "
              f"shot", flush=True)
        metrics[f"generate.goals.{t}"] = float(B)
        metrics[f"generate.plan_loss.{t}"] = float(np.median(planned["loss"]))
        metrics[f"generate.nearest_loss.{t}"] = float(np.median(row["nearest.loss"]))
        for mult in cfg.eval.shoot_budgets:
            metrics[f"generate.{methods.shoot_name(mult)}_loss.{t}"] = float(np.median(row[f"{methods.shoot_name(mult)}.loss"]))
        if B < cfg.eval.goals_per_tool:
            print(f"  generate: tool {t} has {B} goals of eval.goals_per_tool={cfg.eval.goals_per_tool}: too few "
                  f"episodes moved the object {cfg.eval.min_displacement_px} px", flush=True)
    arrays = {k: np.concatenate(v) for k, v in rows.items()}
    for name in method_names(cfg):
        metrics[f"generate.{name}.rollout_steps_per_goal"] = float(np.mean(arrays[f"{name}.steps"]))
        metrics[f"generate.{name}.seconds_per_goal"] = float(np.mean(arrays[f"{name}.seconds"]))
    return arrays, metrics, gcfgs


def run(cfg, quiet: bool = False, parent: Optional[str] = None) -> Generated:
    validate(cfg)
    if cfg.goal_image:
        return run_goal_image(cfg, quiet, parent)
    key = cache_key(cfg)
    with runner.begin(cfg, STAGE, key, "generated.npz", run_name="generate", parent=parent) as st:
        pid = st.run.run_id
        tr = tools_stage.run(cfg, quiet=True, parent=pid)
        if st.hit:
            arrays, meta = load_arrays(st.main, what="generated motions")
            gcfgs = {t: goals.goal_config(tc, int(meta["per_pose"][t])) for t, tc in tool_cfgs(cfg).items()}
        else:
            kn = known(cfg, tr, pid, list(cfg.eval.tools))
            arrays, metrics, gcfgs = _generate(cfg, tr, kn, pid)
            st.save_metrics(metrics)
            meta = {"format": FORMAT, "version": VERSION, "cache_key": key, "methods": method_names(cfg),
                    "per_pose": {t: int(gc.babble.sequences_per_pose) for t, gc in gcfgs.items()}}
            artifacts.save_arrays(st.main, arrays, meta)
        st.publish()
    result = Generated(arrays, list(meta["methods"]), st.main, key, st.hit, st.run.run_id, st.metrics, tr, gcfgs)
    if not quiet:
        m = st.metrics
        lines = [f"  {t:<5} {int(m[f'generate.goals.{t}'])} goals, planning loss {m[f'generate.plan_loss.{t}']:.5f} "
                 f"(nearest training motion {m[f'generate.nearest_loss.{t}']:.5f})" for t in cfg.eval.tools]
        print(runner.summary(st, f"generate: motions for {len(arrays['tool'])} goal images; planner "
                                 f"{m['generate.plan.seconds_per_goal']:.3f} s and "
                                 f"{int(m['generate.plan.rollout_steps_per_goal'])} rollout-steps per goal\n"
                                 + "\n".join(lines), {"motions": st.main}))
    return result


# --------------------------------------------------------------------------- a user's goal image
def run_goal_image(cfg, quiet: bool = False, parent: Optional[str] = None) -> Generated:
    """Plan one motion towards the image at cfg.goal_image, from the first initial pose with the
    object at its usual place (plus eval.object_offset), and write it."""
    from tba.sim import execute

    gc = goals.goal_config(cfg, 1)
    image = goal_image_io.load(cfg.goal_image, (cfg.scene.camera.height, cfg.scene.camera.width))
    key = cache.key(STAGE + "-image", VERSION, {**select(cfg, KEY), "image": goal_image_io.digest(image)},
                    [("tools", tools_stage.cache_key(cfg))], CODE)
    with runner.begin(cfg, STAGE, key, "generated.npz", tool=cfg.tool.name, run_name="generate-image",
                      parent=parent) as st:
        tracking.set_tag(st.run, "tba.goal_image", str(cfg.goal_image))
        tr = tools_stage.run(cfg, quiet=True, parent=st.run.run_id)
        if st.hit:
            arrays, meta = load_arrays(st.main, what="generated motion")
        else:
            kn = known(cfg, tr, st.run.run_id, [cfg.tool.name])
            initial = np.array(gc.babble.initial_poses[0], np.float32)
            xy = np.array(gc.scene.object.pos[:2], np.float32)
            T = cfg.babble.samples
            start = execute.execute(gc, [execute.Job(initial, np.repeat(initial[None], T, 0), xy, keep=True)])[0]
            arrays_like = {"images": start["images"][None], "joints": start["joints"][None],
                           "joint_range": joint_range(cfg)}
            x0 = teacher.make(tr.body.features.extractor, arrays_like, np.array([0])).numpy()[:, 0]
            goal_f = fx.extract(tr.body.features.extractor, image[None])
            planned, steps, sec = plan_goals(cfg, tr.model, kn, cfg.tool.name, x0, goal_f, start["joints"][:1])
            done = execute.execute(gc, [execute.Job(initial, planned["samples"][0], xy)])[0]
            arrays = {"samples": planned["samples"][0], "loss": planned["loss"], "start_image": start["images"][0],
                      "goal_image": image, "final_image": done["final_image"], "final_px": done["final_px"],
                      "start_px": start["final_px"], "prediction": planned["prediction"][0]}
            m = {"generate.plan_loss": float(planned["loss"][0]), "generate.rollout_steps": float(steps),
                 "generate.seconds": float(sec[0]),
                 "generate.executed_shift_px": float(np.linalg.norm(done["final_px"] - start["final_px"]))}
            st.save_metrics(m)
            names = [j.name for j in cfg.scene.arm.joints if j.moving]
            t_s = np.arange(T) * cfg.babble.sample_period_s
            csv = "time_s," + ",".join(names) + "\n" + "".join(
                f"{t:.2f}," + ",".join(f"{q:.5f}" for q in row) + "\n" for t, row in zip(t_s, arrays["samples"]))
            artifacts.write_text(st.output("tables", "planned_motion.csv"), csv)
            figures.labelled_grid(st.output("figures", "goal_image_plan.png"), figures.to_uint8(np.stack([
                arrays["start_image"] / 255.0, image / 255.0,
                fx.decode(tr.body.features.extractor, planned["prediction"][0, -1, :goal_f.shape[1]]),
                arrays["final_image"] / 255.0]))[None], [f"tool {cfg.tool.name}"],
                ["start", "goal image", "predicted final", "executed final"], "a plan from a goal image", zoom=6)
            meta = {"format": FORMAT, "version": VERSION, "cache_key": key, "methods": ["plan"], "per_pose": {}}
            artifacts.save_arrays(st.main, arrays, meta)
        st.publish()
    if not quiet:
        m = st.metrics
        print(runner.summary(st, f"generate: a motion for {cfg.goal_image} with tool {cfg.tool.name}; planning loss "
                                 f"{m['generate.plan_loss']:.5f}; executed, the object moved "
                                 f"{m['generate.executed_shift_px']:.2f} px",
                             {"motion": st.outputs / "tables" / "planned_motion.csv",
                              "figure": st.outputs / "figures" / "goal_image_plan.png (start | goal | predicted | executed)"}))
    return Generated(arrays, ["plan"], st.main, key, st.hit, st.run.run_id, st.metrics, tr, {cfg.tool.name: gc})
