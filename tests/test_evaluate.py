"""Generation and evaluation end to end at tiny scale: babble, features, body, tools,
generate, evaluate through the real stages, scored in the simulator."""

from __future__ import annotations

import sys
from collections import Counter
from pathlib import Path

import mlflow
import numpy as np
import pandas as pd
import pytest
from hydra.errors import ConfigCompositionException

from tba import pipeline, tracking
from tba.config import ConfigError, select
from tba.schema import keyed
from tba.evaluation import (
    execution,
    goal_image,
    known,
    motions,
    proposals,
    scoring,
    stats,
)
from tba.evaluation import methods as methods_
from tba.evaluation.methods import motion, oracle, paper
from tba.recording import entity_rows
from tba.sim import babble as sim_babble
from tba.sim import execute, goals, visibility
from tba.stages import generate as generate_stage
from tba.stages.data import tool_cfg, world
from tests import golden
from tests.conftest import compose_config, tiny_pipeline_config

TOOLS = ["bare", "T", "L", "J"]  # trained, trained, recognised by the tools stage, recognised here


@pytest.fixture(scope="module")
def evaluated(tiny_pipeline):
    cfg = evaluated_config(tiny_pipeline[0])
    st = pipeline.run("evaluate", cfg, quiet=True)
    return cfg, st


def evaluated_config(pipeline_cfg):
    """The tiny pipeline's config switched to evaluating every method on TOOLS."""
    cfg = pipeline_cfg.copy()
    cfg.stage = "evaluate"
    cfg.eval.tools = TOOLS
    cfg.plan.space = "motion"  # both planners: the motion planner as `plan`, the paper's as `paper`
    cfg.eval.methods = ["plan", "paper", "none", "shoot", "shoot10x", "nearest", "oracle", "replay", "outcome",
                        "outcome_px", "outcome_gp", "outcome_gp_pb"]
    cfg.eval.compare_also = ["outcome_gp"]
    return cfg


def _table(cfg, st) -> pd.DataFrame:
    client = mlflow.MlflowClient(tracking_uri=cfg.tracking.uri)
    return pd.read_csv(client.download_artifacts(st.run.run_id, "tables/goals.csv"))


def test_evaluate_runs_the_pipeline_and_logs_every_method_for_every_tool(evaluated):
    cfg, st = evaluated
    client = mlflow.MlflowClient(tracking_uri=cfg.tracking.uri)
    run = client.get_run(st.run.run_id)
    assert run.info.status == "FINISHED"
    m = tracking.run_metrics(client, st.run.run_id)  # every metric: the run's table
    names = ["plan", "paper", "none", "shoot", "shoot10x", "nearest", "replay", "oracle", "outcome", "outcome_px",
             "outcome_gp", "outcome_gp_pb"]
    for tool in TOOLS + ["all"]:
        for method in names:
            p = scoring.metric_prefix(method)
            assert {f"{p}.success.{tool}.{r}{b}" for r in ("r0.5", "r2", "r2.5", "r8") for b in ("", ".lo", ".hi")} <= set(m)
            assert f"{p}.final_error_px.{tool}" in m
        # each method is scored on its own outcomes: the planner's are not doing nothing's
        assert m[f"eval.final_error_px.{tool}"] != m[f"eval.none.final_error_px.{tool}"]
        assert {f"eval.attr.{k}.{tool}" for k in ("goal_recon_mse", "own_motion_final_mse", "plan_loss",
                                                  "predicted_vs_executed_mse")} <= set(m)
        assert f"eval.compare.shoot.{tool}.r2.p" in m
        # the GP planner against every other method too, plan included, on the same goals
        assert {f"eval.compare_outcome_gp.{b}.{tool}.r2.p" for b in ("plan", "nearest", "shoot")} <= set(m)
        assert m[f"eval.compare_outcome_gp.plan.{tool}.r2.diff"] == pytest.approx(
            -m[f"eval.compare.outcome_gp.{tool}.r2.diff"])
    for k in [k for k in m if k.endswith(".p")]:  # Holm over the run's family, never below the raw p
        assert m[k] <= m[k + "_holm"] <= 1.0
    # over all tools: the interval that resamples whole motions beside the per-row one
    assert m["eval.success.all.r2.cluster_lo"] <= m["eval.success.all.r2"] <= m["eval.success.all.r2.cluster_hi"]
    assert "eval.compare.shoot.all.r2.p_rows" in m
    assert m["eval.cost.plan.rollout_steps_per_goal"] > 0 and m["eval.cost.none.rollout_steps_per_goal"] == 0
    assert m["eval.cost.outcome.rollout_steps_per_goal"] == 0  # its model is the outcome model, not the MTRNN
    assert run.data.tags["tba.method.outcome_px"] == "model,labels" and run.data.tags["tba.method.outcome"] == "model"
    assert run.data.tags["tba.method.outcome_gp"] == "model,labels" and m["eval.cost.outcome_gp.rollout_steps_per_goal"] == 0
    # shooting at 1x spends the planner's rollout-steps, at 10x ten times as many (to a candidate)
    steps = cfg.babble.samples - 1
    assert abs(m["eval.cost.shoot.rollout_steps_per_goal"] - m["eval.cost.plan.rollout_steps_per_goal"]) < steps
    assert abs(m["eval.cost.shoot10x.rollout_steps_per_goal"] - 10 * m["eval.cost.plan.rollout_steps_per_goal"]) < steps
    figures = {a.path for a in client.list_artifacts(st.run.run_id, "figures")}
    assert {"figures/fig17_success_vs_radius.png", "figures/fig23_trajectories.png",
            "figures/fig18_21_filmstrip_L.png"} <= figures
    rows = entity_rows(client.download_artifacts(st.run.run_id, "recordings/evaluate.rrd"))
    assert rows["/T/executed"] == rows["/T/goal"] > 0 and rows["/J/predicted"] > 0
    # generate and the forward-model ladder ran nested in evaluate, tools in generate
    runs = client.search_runs([run.info.experiment_id], filter_string=f"tags.mlflow.parentRunId = '{st.run.run_id}'")
    child = {r.data.tags["tba.stage"]: r for r in runs}
    assert sorted(child) == ["generate", "ladder"]
    # the ladder's headline is the evaluate run's too, beside the chain
    lm = tracking.run_metrics(client, child["ladder"].info.run_id)
    assert lm["ladder.body.moved_px.all"] == m["eval.ladder.body.moved_px.all"]
    assert m["eval.ladder.stays.moved_x_stays.all"] == 1.0 and "eval.ladder.reference.worst_x_stays" in m
    # the episodes passed over for the goal sets, by reason, per tool and over all, as generate counted them
    gm = tracking.run_metrics(client, child["generate"].info.run_id)
    for r in visibility.REASONS:
        assert m[f"eval.left_out.{r}.all"] == sum(gm[f"generate.left_out.{r}.{t}"] for t in TOOLS)
    assert m["eval.left_out.still.all"] > 0 and m["eval.visible_margin_px"] == pytest.approx(1.46, abs=0.02)


def test_every_rate_can_be_recomputed_from_the_per_goal_table(evaluated):
    cfg, st = evaluated
    table, m = _table(cfg, st), st.metrics
    assert set(table.method) == {"plan", "paper", "none", "shoot", "shoot10x", "nearest", "replay", "oracle", "outcome",
                                 "outcome_px", "outcome_gp", "outcome_gp_pb"}
    z = 1.959964  # the normal's 97.5 % point
    for (method, tool), g in table.groupby(["method", "tool"]):
        k = f"{scoring.metric_prefix(method)}.success.{tool}.r2"
        # the error from the table's own coordinates, the Wilson score interval written out
        err = np.hypot(g.achieved_u - g.goal_u, g.achieved_v - g.goal_v)
        s, n = int((err <= 2).sum()), len(g)
        centre, half = (s + z**2 / 2) / (n + z**2), z * np.sqrt(s * (n - s) / n + z**2 / 4) / (n + z**2)
        assert m[k] == pytest.approx(s / n)
        assert (m[k + ".lo"], m[k + ".hi"]) == pytest.approx((centre - half, centre + half), abs=1e-6)
    assert (table[table.method == "oracle"].groupby("tool").size() == cfg.eval.oracle_goals_per_tool).all()
    # the GP planners' own link (c): their predicted pixel against the executed one, beside "it stays"
    for method in ("outcome_gp", "outcome_gp_pb"):
        g = table[table.method == method]
        miss = np.hypot(g.predicted_u - g.achieved_u, g.predicted_v - g.achieved_v)
        stays = np.hypot(g.start_u - g.achieved_u, g.start_v - g.achieved_v)
        assert m[f"eval.chain.consistency_px.{method}.all"] == pytest.approx(miss.median())
        assert m[f"eval.chain.consistency_baseline_px.{method}.all"] == pytest.approx(stays.median())
    assert table[~table.method.str.startswith("outcome_gp")].predicted_u.isna().all()
    plan = table[table.method == "plan"]
    assert np.allclose(plan.error_cm, plan.error_px * m["eval.cm_per_px"])
    # a (pose, sequence) names one motion and object start for every tool, the bare hand's too
    starts = plan.groupby(["pose", "in_pose"])[["start_x_cm", "start_y_cm"]].nunique()
    # (shared by several tools: which tools keep a motion depends on where their pushes leave the object)
    assert (starts == 1).all().all() and plan.groupby(["pose", "in_pose"]).tool.nunique().max() > 1


def test_doing_nothing_succeeds_exactly_on_goals_whose_object_moved_less_than_r(evaluated):
    cfg, st = evaluated
    table = _table(cfg, st)
    none = table[table.method == "none"]
    for r in cfg.eval.radii:
        assert st.metrics[f"eval.none.success.all.{stats.radius_name(r)}"] == pytest.approx(
            (none.goal_shift_px <= r).mean())
    # executed in the simulator, no motion leaves the object where the goal episode started it
    assert np.allclose(none.error_px, none.goal_shift_px, atol=0.5)


def test_the_outcome_is_scored_from_the_simulator_not_from_the_model(evaluated):
    cfg, _ = evaluated
    gen = pipeline.run("generate", cfg, quiet=True)
    with execute.pool_on_demand(cfg) as pool_for:
        worlds = {t: select(gc, keyed("babble")) for t, gc in gen.goal_cfgs.items()}
        final, _, _ = execution.execute_methods(cfg, gen, methods_.selected(cfg), pool_for, worlds)
    table = scoring.goal_table(cfg, gen, final, 0.5)
    # nonsense predictions change no score: the table reads the executed outcome only
    for k in [k for k in gen.arrays if k.endswith(".prediction")]:
        gen.arrays[k] = np.random.default_rng(0).random(gen.arrays[k].shape)
    assert table.equals(scoring.goal_table(cfg, gen, final, 0.5))
    # and a moved outcome moves its score by exactly that much
    moved = {m: v.copy() for m, v in final.items()}
    moved["plan"][:, 0] += 3.0
    plan = scoring.goal_table(cfg, gen, moved, 0.5).query("method == 'plan'")
    expected = np.hypot(final["plan"][:, 0] + 3.0 - gen.arrays["goal_px"][:, 0],
                        final["plan"][:, 1] - gen.arrays["goal_px"][:, 1])
    assert np.allclose(plan.error_px, expected) and np.allclose(plan.error_cm, 0.5 * expected)
    assert not np.array_equal(final["plan"], final["none"])  # the planned motions did move something


def _known(cfg, tr) -> known.Known:
    """What the model knows of TOOLS (J, which the tools stage never saw, recognised on its babbling)."""
    return known.with_new_tools(cfg, tr, TOOLS, lambda t: pipeline.run("babble", tool_cfg(cfg, t), quiet=True).arrays)


def _tool_goals(cfg, tool: str):
    """(generated arrays, rows of `tool`, the planners' arguments for its goals)."""
    gen = pipeline.run("generate", cfg, quiet=True)
    a = gen.arrays
    kn = _known(cfg, gen.tools)
    sel = a["tool"] == tool
    return a, sel, (gen.tools.model, kn, tool, a["start_frame"][sel], a["goal_features"][sel], a["goal_joints"][sel, 0])


def test_planning_lowers_the_planning_loss_on_real_goals(evaluated):
    cfg, _ = evaluated
    a, sel, args = _tool_goals(cfg, "T")
    cfg0 = cfg.copy()
    cfg0.plan.iterations = 0
    before = paper.plan_goals(cfg0, *args)
    after = paper.plan_goals(cfg, *args)
    assert after["loss"].mean() < before["loss"].mean()
    # the paper's planner, stored as method `paper` beside the motion planner
    assert np.allclose(after["loss"], a["paper.loss"][sel], rtol=1e-4, atol=1e-7)


def test_the_motion_planner_is_reproduced_and_beats_its_own_first_random_draw(evaluated):
    cfg, _ = evaluated
    a, sel, args = _tool_goals(cfg, "T")
    args = (*args, motions.candidate_seeds(cfg.eval.goal_seed, TOOLS.index("T"), a["episode"][sel]))
    again = motion.plan_motions(cfg, *args)
    assert np.allclose(again["loss"], a["plan.loss"][sel], rtol=1e-4, atol=1e-7)  # the stored plan is this one
    assert np.allclose(again["samples"], a["plan.samples"][sel], atol=1e-5)
    cfg1 = cfg.copy()
    cfg1.plan.cem_iterations = 1  # random shooting: the first iteration alone
    first = motion.plan_motions(cfg1, *args)
    assert (again["loss"] <= first["loss"] + 1e-7).all() and again["loss"].mean() < first["loss"].mean()
    assert (again["steps"] == cfg.plan.cem_iterations * cfg.plan.candidates * (cfg.babble.samples - 1)).all()


def test_the_chain_metrics_are_the_medians_of_the_per_goal_table(evaluated):
    cfg, st = evaluated
    plan = _table(cfg, st).query("method == 'plan'")
    m = st.metrics
    d = lambda u, v, u2, v2: np.hypot(plan[u] - plan[u2], plan[v] - plan[v2])  # noqa: E731
    # each link's distance from the positions in the table, computed here again
    assert np.allclose(plan.chain_features_px, d("goal_read_u", "goal_read_v", "goal_u", "goal_v"), atol=1e-4)
    assert np.allclose(plan.chain_fidelity_px, d("own_motion_pred_u", "own_motion_pred_v", "goal_u", "goal_v"), atol=1e-4)
    assert np.allclose(plan.chain_fidelity_start_px, d("start_u", "start_v", "goal_u", "goal_v"), atol=1e-4)
    assert np.allclose(plan.chain_consistency_px, d("plan_pred_u", "plan_pred_v", "achieved_u", "achieved_v"), atol=1e-4)
    assert np.allclose(plan.chain_consistency_start_px, d("start_u", "start_v", "achieved_u", "achieved_v"), atol=1e-4)
    for tool, g in [*plan.groupby("tool"), ("all", plan)]:
        for link, base in (("features", "chain_features_usual_px"), ("fidelity", "chain_fidelity_start_px"),
                           ("consistency", "chain_consistency_start_px")):
            assert m[f"eval.chain.{link}_px.{tool}"] == pytest.approx(np.median(g[f"chain_{link}_px"]))
            assert m[f"eval.chain.{link}_baseline_px.{tool}"] == pytest.approx(np.median(g[base]))
        assert m[f"eval.chain.fidelity_feature_mse.{tool}"] == pytest.approx(g.chain_fidelity_feature_mse.mean())


def test_replaying_a_goal_episode_from_its_samples_reaches_its_goal(make_cfg):
    # the paper's 30 samples: the tiny scale's 10 squeeze a motion into 2 s (see test_babble)
    cfg = make_cfg("tool=T", "babble.samples=30", "eval.goals_per_tool=8")
    arrays, idx, _ = goals.goal_episodes(cfg, lambda c: pipeline.run("babble", c, quiet=True).arrays)
    gc = proposals.goal_config(cfg, arrays)

    starts = sim_babble.plan(gc)[2]
    jobs = [execute.Job(arrays["joints"][i, 0], arrays["joints"][i], starts[i]) for i in idx]
    reached = np.array([o["final_px"] for o in execute.execute(gc, jobs)])
    err = np.linalg.norm(reached - arrays["object_px"][idx, -1], axis=1)
    # contact is chaotic: a push replayed through interpolated set-points can land a little
    # elsewhere (97.5 % of 40 such goals within 0.5 px here, the worst 0.8 px)
    assert np.mean(err < 0.5) >= 7 / 8 and np.median(err) < 0.2, err


def test_babbling_style_candidates_start_at_rest_at_the_start_pose_within_the_pose_range(make_cfg):
    cfg = make_cfg()
    start = np.array(cfg.babble.initial_poses[1])
    c = motions.babbling_motions(cfg.babble, start, 50, np.random.default_rng(0))
    assert c.shape == (50, cfg.babble.samples, 3)
    assert np.allclose(c[:, 0], start)
    assert (c >= np.minimum(start, cfg.babble.pose_low) - 1e-6).all()
    assert (c <= np.maximum(start, cfg.babble.pose_high) + 1e-6).all()
    # the first n of a larger draw are the n-draw (the oracle tries shooting's first candidates)
    assert np.array_equal(c[:5], motions.babbling_motions(cfg.babble, start, 5, np.random.default_rng(0)))


def test_a_goal_image_file_is_planned_for_and_the_motion_written(evaluated, tmp_path):
    from PIL import Image

    cfg, _ = evaluated
    gen = pipeline.run("generate", cfg, quiet=True)
    big = np.kron(gen.arrays["goal_image"][0], np.ones((2, 2), np.uint8))  # 64x48: resized to 32x24
    Image.fromarray(big).save(tmp_path / "goal.png")
    c = cfg.copy()
    c.stage, c.goal_image = "generate", str(tmp_path / "goal.png")
    r = pipeline.run(pipeline.requested(c), c, quiet=True)  # `tba stage=generate goal_image=PATH`
    assert np.array_equal(r.arrays["goal_image"], gen.arrays["goal_image"][0])
    motion = pd.read_csv(r.path.parent / "outputs" / "tables" / "planned_motion.csv")
    assert list(motion.columns) == ["time_s", "shoulder_yaw", "elbow", "wrist_yaw"] and len(motion) == cfg.babble.samples


@pytest.mark.parametrize("image,message", [
    (np.zeros((24, 30), np.uint8), "30x24 pixels"),
    (np.zeros((12, 16), np.uint8), "16x12 pixels"),
    (np.full((24, 32), np.nan), "NaN"),
    (np.zeros((24, 32, 2)), "shape \\[24, 32, 2\\]"),
])
def test_a_bad_goal_image_is_refused_naming_what_is_wrong(tmp_path, image, message):
    np.save(tmp_path / "goal.npy", image)
    with pytest.raises(ConfigError, match=message):
        goal_image.load(tmp_path / "goal.npy", (24, 32))


def test_a_missing_goal_image_file_is_refused(tmp_path):
    with pytest.raises(ConfigError, match="no such file"):
        goal_image.load(tmp_path / "none.png", (24, 32))
    (tmp_path / "bad.png").write_bytes(b"not an image")
    with pytest.raises(ConfigError, match="not an image"):
        goal_image.load(tmp_path / "bad.png", (24, 32))


def test_an_unknown_evaluated_tool_is_refused_listing_the_known_ones(make_cfg):
    from tba.validate import validate

    with pytest.raises(ConfigError, match="unknown tool 'spoon'.*bare"):
        validate(make_cfg("stage=evaluate", "eval.tools=[T,spoon]"))


def test_the_object_spread_of_babbling_is_part_of_its_cache_key(make_cfg):
    assert pipeline.key("babble", make_cfg()) != pipeline.key("babble", make_cfg("babble.object_spread=[0.0,0.0]"))


def test_success_statistics_match_their_definitions():
    lo, hi = stats.wilson(7, 20)
    p, z = 0.35, 1.959963984540054
    centre, half = (p + z * z / 40) / (1 + z * z / 20), z / (1 + z * z / 20) * np.sqrt(p * (1 - p) / 20 + z * z / 1600)
    assert (lo, hi) == pytest.approx((centre - half, centre + half))
    a = np.array([1, 1, 1, 1, 1, 1, 0, 0], bool)
    b = np.array([0, 0, 0, 0, 0, 1, 0, 1], bool)
    pval, only_a, only_b = stats.mcnemar(a, b)
    assert (only_a, only_b) == (5, 1) and pval == pytest.approx(2 * (1 + 6) / 64)  # exact binomial, two-sided
    assert stats.radius_name(2.0) == "r2" and stats.radius_name(2.5) == "r2.5"


def test_holm_multiplies_the_kth_smallest_p_by_m_minus_k_plus_1_and_stays_monotone():
    assert stats.holm({"a": 0.01, "b": 0.04, "c": 0.03}) == pytest.approx({"a": 0.03, "c": 0.06, "b": 0.06})
    assert stats.holm({"a": 0.6, "b": 0.9}) == {"a": 1.0, "b": 1.0}


def test_goals_that_share_a_motion_across_tools_count_once_in_the_intervals():
    rng = np.random.default_rng(3)
    success = rng.random(60) < 0.4
    alone = stats.cluster_rate_interval(success, np.arange(60))
    # the same 60 outcomes seen by seven tools: 420 rows but no more information
    copies, clusters = np.repeat(success, 7), np.repeat(np.arange(60), 7)
    clustered, rows = stats.cluster_rate_interval(copies, clusters), stats.wilson(int(copies.sum()), len(copies))
    assert clustered == pytest.approx(alone, abs=0.02)
    assert clustered[1] - clustered[0] > 2 * (rows[1] - rows[0])  # sqrt(7) = 2.6 times the rows' width
    a, b = rng.random(60) < 0.6, rng.random(60) < 0.3
    p_once, *_ = stats.cluster_paired(a, b, np.arange(60))
    p_seven, lo, hi = stats.cluster_paired(np.repeat(a, 7), np.repeat(b, 7), clusters)
    assert p_seven == pytest.approx(p_once, abs=0.01) and lo < a.mean() - b.mean() < hi
    assert stats.mcnemar(np.repeat(a, 7), np.repeat(b, 7))[0] < p_once / 100  # what the rows would claim
    assert stats.cluster_paired(a, a, np.arange(60))[0] == 1.0


def test_sequence_i_of_a_pose_is_the_same_motion_whatever_the_sequences_per_pose(make_cfg):
    # the bare hand's goal set babbles twice the tools' sequences per pose: its episode numbers
    # run ahead, its index within the pose names the same motion
    few, many = make_cfg("tool=T", "babble.sequences_per_pose=3"), make_cfg("tool=bare", "babble.sequences_per_pose=6")
    (p3, pose3, s3), (p6, pose6, s6) = sim_babble.plan(few), sim_babble.plan(many)
    i3 = scoring.index_in_pose(np.arange(len(pose3)), pose3, 3)
    i6 = scoring.index_in_pose(np.arange(len(pose6)), pose6, 6)
    assert list(i3) == [0, 1, 2] * 2 and list(i6) == list(range(6)) * 2
    for k in range(len(pose3)):
        (j,) = np.flatnonzero((pose6 == pose3[k]) & (i6 == i3[k]))
        assert j != k or pose3[k] == 0  # pose 1's sequences sit 3 places later among the 6 per pose
        assert np.array_equal(p3[k], p6[j]) and np.array_equal(s3[k], s6[j])


def test_a_motion_is_one_cluster_across_tools_even_when_every_object_starts_at_one_place():
    # Fig. 22's goal sets (object_spread 0): 2 poses x 5 sequences, one object start for all,
    # the bare hand's episode numbers 5 higher per pose (it babbled 10 per pose, the tools 5)
    rows = [(t, p, i, i + p * (10 if t == "bare" else 5)) for t in ("T", "L", "bare") for p in (0, 1) for i in range(5)]
    table = pd.DataFrame(rows, columns=["tool", "pose", "in_pose", "episode"]).assign(start_x_cm=54.0, start_y_cm=6.0)
    ids = scoring.motion_clusters(table)
    assert len(np.unique(ids)) == 10  # one per (pose, sequence), not one per pose nor per episode number
    per_tool = [ids[table.tool.to_numpy() == t] for t in ("T", "L", "bare")]
    assert all((per_tool[0] == other).all() for other in per_tool[1:])  # shared across the tools


def test_untrained_starts_lie_outside_the_trained_region_by_the_offset(make_cfg):

    far = make_cfg("eval.object_offset=[0.0,0.18]", "eval.object_spread=[0.0,0.0]")
    starts = sim_babble.plan(goals.goal_config(far, 2))[2]
    # the trained starts reach y = -0.12 + 0.14: a start at y = 0.06 is 4 cm beyond
    assert scoring.distance_to_trained_cm(far, starts) == pytest.approx(4.0)
    near = make_cfg()
    assert (scoring.distance_to_trained_cm(near, sim_babble.plan(goals.goal_config(near, 4))[2]) == 0).all()


def test_evaluation_works_from_an_untrained_object_start_and_a_pose_between_the_trained_ones(evaluated):
    cfg, _ = evaluated
    c = cfg.copy()
    c.eval.tools = ["T"]
    c.eval.goals_per_tool = 2
    c.eval.object_offset, c.eval.object_spread = [0.0, 0.18], [0.0, 0.0]
    c.eval.initial_poses = [[-0.5, 1.1, 0.0]]
    st = pipeline.run("evaluate", c, quiet=True)
    m = st.metrics
    assert m["eval.goals.T"] == 2 and m["eval.start_outside_trained_cm.min"] == pytest.approx(4.0)
    assert (st.outputs / "figures" / "fig22_untrained_start_T.png").exists()
    table = pd.read_csv(st.outputs / "tables" / "goals.csv")
    assert table.goal_set.str.startswith("untrained").all()
    # the replayed goal motion starts from the new pose and still reaches its goal
    assert (table[table.method == "replay"].error_px < 2.0).all()


def test_goal_set_results_run_once_and_another_planner_reuses_them(evaluated, monkeypatch):
    cfg, st = evaluated
    root = Path(cfg.paths.cache) / oracle.STAGE
    entries = sorted(root.iterdir())
    stamps = [(e / "oracle.npz").stat().st_mtime_ns for e in entries]
    assert len(entries) >= len(TOOLS)  # one per tool of each goal set evaluated so far
    episodes = []
    real = execute.execute
    monkeypatch.setattr(execute, "execute", lambda gc, jobs, pool=None, label="": episodes.append((label, len(jobs)))
                        or real(gc, jobs, pool, label))
    other = cfg.copy()
    other.plan.iterations = cfg.plan.iterations + 1  # another planner: new plans, the same goals
    other.eval.tools = TOOLS[:2]  # two of the goal sets are enough to show the reuse
    again = pipeline.run("evaluate", other, quiet=True)
    assert not again.hit
    # only the methods that use the model ran episodes: no oracle candidate, no replay or none
    uses_model = [m.name for m in methods_.selected(cfg) if m.uses_model]
    scored = [n for label, n in episodes if label.startswith("evaluate")]
    assert scored == [cfg.eval.goals_per_tool] * len(uses_model) * 2
    # besides them, the filmstrips' few goals run again with every frame kept (figures only)
    assert sum(n for label, n in episodes if label.startswith("frames")) <= cfg.eval.example_goals * 2
    assert all(again.metrics[f"eval.simulated.{m}"] == 0 for m in ("oracle", "none", "replay"))
    assert again.metrics["eval.simulated.plan"] == cfg.eval.goals_per_tool * 2
    assert sorted(root.iterdir()) == entries and [(e / "oracle.npz").stat().st_mtime_ns for e in entries] == stamps
    for m in ("oracle", "none", "replay"):  # the same outcomes, read back
        first, second = (_table(c, s).query(f"method == '{m}' and tool in {TOOLS[:2]}") for c, s in ((cfg, st), (other, again)))
        assert np.array_equal(first[["achieved_u", "achieved_v"]].to_numpy(), second[["achieved_u", "achieved_v"]].to_numpy())


def test_the_default_planner_is_the_papers_and_the_methods_resolve_by_name(make_cfg):
    cfg = make_cfg()
    assert cfg.plan.space == "cs0" and "paper" not in cfg.eval.methods
    names = [m.name for m in methods_.selected(cfg)]
    assert names[0] == "plan" and set(names) == set(cfg.eval.methods)
    assert methods_.resolve("shoot3x").propose is methods_.resolve("shoot").propose
    flags = {m.name: m.flags() for m in methods_.selected(cfg)}
    assert flags["replay"] == "goal_motion" and flags["oracle"] == "simulator" and flags["plan"] == "model"


@pytest.mark.parametrize("methods,message", [
    ("[none,shoot]", "lacks 'plan'"),
    ("[plan,shot]", "unknown method 'shot'.*nearest.*shoot"),
    ("[plan,nearest,nearest]", "names a method twice"),
    ("[plan,tba.no_such_module:M]", "cannot load 'tba.no_such_module:M'"),
    ("[plan,tba.config:Config]", "not a tba.evaluation.methods.Method"),
])
def test_bad_method_names_are_refused_naming_the_fix(make_cfg, methods, message):
    from tba.validate import validate

    with pytest.raises(ConfigError, match=message):
        validate(make_cfg("stage=evaluate", f"eval.methods={methods}"))


@pytest.mark.parametrize("also", ["[shoot]", "[plan]"])
def test_a_method_compared_besides_the_planner_must_be_one_of_the_run_other_than_plan(make_cfg, also):
    from tba.validate import validate

    with pytest.raises(ConfigError, match="eval.compare_also names .* other than plan"):
        validate(make_cfg("stage=evaluate", "eval.methods=[plan,nearest]", f"eval.compare_also={also}"))


def _stay_twice(ctx, g, name):
    """A method of a test's own: no motion, proposed by this file (declared as using the model, so
    its outcomes are not shared with `none`'s)."""
    B = len(g.start_joints)
    return {"samples": np.repeat(g.start_joints[:, None], ctx.cfg.babble.samples, 1), "loss": np.zeros(B),
            "steps": np.zeros(B, np.int64), "seconds": np.zeros(B)}


STAY = methods_.Method("stay", _stay_twice)


def test_a_method_defined_in_a_test_file_runs_in_evaluate_beside_the_built_in_ones(evaluated):
    cfg, _ = evaluated
    c = cfg.copy()
    c.eval.tools, c.eval.goals_per_tool = ["T"], 3
    c.eval.methods = ["plan", "none", f"{__name__}:STAY", "replan"]
    c.eval.compare_also = []
    c.plan.replan_every = 4  # tiny scale's 10 samples: re-planned after samples 4 and 8
    st = pipeline.run("evaluate", c, quiet=True)
    table = _table(c, st)
    replan = table[table.method == "replan"]
    assert len(replan) == 3 and (replan.sim_episodes == 2 + 1).all()  # two looks, then its execution
    # the planner against re-planning: McNemar on the same goals' successes within 2 px
    hit = {m: table[table.method == m].sort_values("goal").error_px.to_numpy() <= 2.0 for m in ("plan", "replan")}
    p, only_plan, only_replan = stats.mcnemar(hit["plan"], hit["replan"])
    k = "eval.compare.replan.T.r2"
    assert (st.metrics[f"{k}.p"], st.metrics[f"{k}.only_plan"], st.metrics[f"{k}.only_baseline"]) == (
        p, only_plan, only_replan)
    mine = table[table.method == "stay"]
    assert len(mine) == 3  # scored in the simulator like any method: staying put is doing nothing
    assert np.allclose(mine.error_px.to_numpy(), table[table.method == "none"].error_px.to_numpy())
    assert "eval.stay.success.T.r2" in st.metrics and st.metrics["eval.simulated.stay"] == 3
    # the recovery filmstrip exists exactly when a goal missed by the plan was reached by re-planning
    plan, again = (table[table.method == m].set_index("goal").error_px for m in ("plan", "replan"))
    recovered = ((plan > 2.0) & (again <= 2.0)).any()
    assert (st.outputs / "figures" / "replan_recovery.png").exists() == recovered


def test_the_recovered_goals_are_those_the_plan_missed_and_replan_reached_biggest_gain_first():
    from tba.evaluation.figures import recovered

    arrays = {"tool": np.array(["T", "T", "T", "L"]), "goal": np.array([0, 1, 2, 0])}
    err = {"plan": [5.0, 1.0, 9.0, 3.0], "replan": [1.5, 0.5, 1.0, 2.5]}
    table = pd.DataFrame([{"tool": t, "goal": g, "method": m, "error_px": err[m][i]}
                          for m in err for i, (t, g) in enumerate(zip(arrays["tool"], arrays["goal"]))])
    assert recovered(table, arrays, 2.0, 5) == [2, 0]  # goal 1 never missed, L goal 0 never reached
    assert recovered(table, arrays, 2.0, 1) == [2]


def test_a_cached_evaluate_computes_every_upstream_key_once(evaluated, monkeypatch):
    from tba import cache

    cfg, st = evaluated
    made = []
    real = cache.key
    monkeypatch.setattr(cache, "key", lambda *a, **k: made.append(real(*a, **k)) or made[-1])
    again = pipeline.run("evaluate", cfg, quiet=True)
    assert again.hit and again.key == st.key
    stages = Counter(a for a in made)
    assert max(stages.values()) == 1, [k for k, n in stages.items() if n > 1]  # no key computed twice
    # and each stage's own key once: evaluate, generate, tools, body, the extractor and its evaluation
    assert len(made) >= 6


def test_the_printed_summary_fits_100_columns_and_names_the_full_table(evaluated, capsys):
    cfg, st = evaluated
    pipeline.run("evaluate", cfg)  # a cache hit prints the same summary
    out = capsys.readouterr().out
    blocks = [b.splitlines() for b in out[out.index("\ntool "):out.index("chain, median")].strip().split("\n\n")]
    # twelve methods: in blocks of at most 100 columns, every method in one of them
    assert len(blocks) > 1 and all(len(t) == len(cfg.eval.tools) + 2 for t in blocks)
    assert max(len(line) for t in blocks for line in t) <= 100
    assert sorted(m for t in blocks for m in t[0].split()[2:]) == sorted(methods_.resolve(m).name
                                                                         for m in cfg.eval.methods)
    assert "/" in blocks[0][1] and "success.md" in out  # rates as r2/r4, the full table named
    assert all(len(line) <= 100 for line in out[out.index("chain, median"):].splitlines()[:4])
    passed_over = out[out.index("episodes passed over"):].splitlines()[:5]
    assert [line.split()[0] for line in passed_over[1:]] == ["moved", "started", "ended", "ended"]
    assert all(len(line) <= 100 for line in passed_over)


def test_replan_that_never_looks_again_is_the_papers_plan(evaluated):
    cfg, _ = evaluated
    gen = pipeline.run("generate", cfg, quiet=True)  # the evaluated goals' plans, `paper` among them
    c = cfg.copy()
    c.plan.replan_every = c.babble.samples  # no sample at which to look again
    tr = gen.tools
    g, _, _, _ = proposals.goal_batch(generate_stage.tool_cfgs(c)["T"], TOOLS.index("T"), tr.body.features.extractor,
                                    lambda c: pipeline.run("babble", c, quiet=True).arrays, world)
    kn = _known(c, tr)
    ctx = methods_.Context(c, tr.model, kn, 0, lambda jobs: None, tr.body.features.extractor)
    got = methods_.resolve("replan").propose(ctx, g, "replan")
    assert np.allclose(got["samples"], gen.arrays["paper.samples"][gen.arrays["tool"] == "T"], atol=1e-6)
    assert (got["sim_episodes"] == 0).all()


@pytest.mark.slow
def test_a_second_extractor_scored_on_the_same_goals_simulates_no_oracle_none_or_replay_episode(evaluated):
    cfg, st = evaluated
    root = Path(cfg.paths.cache) / oracle.STAGE
    before = {e.name: (e / "oracle.npz").stat().st_mtime_ns for e in root.iterdir()}
    som = cfg.copy()
    som.features = compose_som_features(cfg)
    again = pipeline.run("evaluate", som, quiet=True)
    assert again.key != st.key  # another extractor, body, PB and plans: the same goal sets
    assert all(again.metrics[f"eval.simulated.{m}"] == 0 for m in ("oracle", "none", "replay"))
    assert again.metrics["eval.simulated.plan"] > 0
    assert {e.name: (e / "oracle.npz").stat().st_mtime_ns for e in root.iterdir()} == before


def compose_som_features(cfg):
    """cfg's features group switched to the SOM at tiny scale, as `features=som scale=tiny` composes it."""
    return compose_config("scale=tiny", "features=som", *(f"features.{k}={v}" for k, v in
                                                          (("tools", "[" + ",".join(cfg.features.tools) + "]"),
                                                           ("eval_tools", "[" + ",".join(cfg.features.eval_tools) + "]")))
                          ).features


RAKE = ("name: rake\nsegments:\n  - {length: 0.18, width: 0.02}\n"
        "  - {length: 0.16, width: 0.02, x: 0.18, y: -0.08, angle: 90}\n")


@pytest.mark.slow
def test_a_users_own_yaml_tool_is_babbled_recognised_planned_and_scored(evaluated, tmp_path):
    from omegaconf import OmegaConf

    from tba.config import ToolConfig

    cfg, _ = evaluated
    c = cfg.copy()
    c.tool = OmegaConf.merge(OmegaConf.structured(ToolConfig), OmegaConf.create(RAKE))  # as tool=rake composes it
    c.eval.tools, c.eval.goals_per_tool, c.eval.methods = ["rake"], 2, ["plan", "none", "nearest"]
    c.eval.compare_also = []
    st = pipeline.run("evaluate", c, quiet=True)
    m = st.metrics
    rake = _table(c, st).query("method == 'plan' and tool == 'rake'")
    assert m["eval.goals.rake"] == 2 == len(rake)
    assert m["eval.success.rake.r4"] == (rake.error_px <= 4.0).mean()  # scored from its own episodes
    gen = pipeline.run("generate", c, quiet=True)
    trained = set(gen.tools.tool)
    assert "rake" not in trained and np.isfinite(gen.arrays["tool_pb"]).all()  # its PB recognised here
    assert not np.allclose(gen.arrays["tool_pb"][0], np.zeros_like(gen.arrays["tool_pb"][0]))


def test_the_tiny_pipeline_gives_the_stored_results_bit_for_bit(evaluated):
    # tests/golden.py stored them before the stages became declarations over one runner
    table, metrics = golden.results(evaluated[1])
    want_table, want_metrics = golden.stored()
    pd.testing.assert_frame_equal(table, want_table, check_exact=True)
    assert metrics.keys() == want_metrics.keys()
    same = lambda a, b: a == b or (np.isnan(a) and np.isnan(b))  # noqa: E731
    assert [k for k in metrics if not same(metrics[k], want_metrics[k])] == []


def test_every_run_logs_at_most_100_mlflow_metrics_the_headlines_and_every_metric_in_its_table(evaluated):
    cfg, st = evaluated
    client = mlflow.MlflowClient(tracking_uri=cfg.tracking.uri)
    runs = client.search_runs([client.get_experiment_by_name(cfg.tracking.experiment).experiment_id],
                              "attributes.status = 'FINISHED'")
    stages = {r.data.tags.get("tba.stage") for r in runs if len(r.data.metrics) > 2}
    assert {"babble", "features", "body", "tools", "generate", "ladder", "evaluate"} <= stages
    for r in runs:
        assert len(r.data.metrics) <= 100, (r.data.tags.get("tba.stage"), len(r.data.metrics))
    logged = client.get_run(st.run.run_id).data.metrics
    table = tracking.run_metrics(client, st.run.run_id)
    assert len(table) > 1000  # the grids: in the table only
    assert all(k in table and (v == table[k] or np.isnan(v) and np.isnan(table[k])) for k, v in logged.items())
    headline = ["eval.success.all.r2", "eval.success.all.r4", "eval.nearest.success.all.r4", "eval.none.success.all.r2",
                "eval.oracle.success.all.r4", "eval.compare.nearest.all.r4.p_holm", "eval.chain.fidelity_px.all",
                "eval.chain.fidelity_baseline_px.all", "eval.chain.features_px.all", "eval.ladder.reference.moved_x_stays.all",
                "eval.goals.all"]
    assert set(headline) <= set(logged)
    assert {"eval.success.T.r2", "eval.success.all.r0.5", "eval.success.all.r2.lo"} <= set(table) - set(logged)


HELD = '''"""Method `held`: the arm held at its start pose plus eval.held_shift rad on every joint
(a test's method, placed beside the built-in ones)."""

from dataclasses import dataclass

import numpy as np

from tba.config import ANY, setting
from tba.evaluation.methods import Method, Role


@dataclass
class Settings:
    held_shift: float = setting(0.0, ANY, key="generate")  # rad added to the start pose


def propose(ctx, g, name):
    B = len(g.start_joints)
    q = g.start_joints + ctx.cfg.eval.held_shift
    return {"samples": np.repeat(q[:, None], ctx.cfg.babble.samples, 1), "loss": np.full(B, np.nan),
            "steps": np.zeros(B, np.int64), "seconds": np.zeros(B)}


METHOD = Method("held", propose, uses_model=False, role=Role.baseline, label="holding still",
                defaults=("held",), settings={"eval": Settings})
'''


@pytest.fixture
def method_module(tmp_path, monkeypatch):
    """tests' method `held` as one more module of tba/evaluation/methods/ (the package's path
    extended to tmp_path), the schema rebuilt with it and rebuilt again without it after."""
    from tba import schema

    (tmp_path / "held.py").write_text(HELD)
    monkeypatch.setattr(methods_, "__path__", [*methods_.__path__, str(tmp_path)])
    for f in (schema.schema, schema.declarations):
        f.cache_clear()
    schema.register_configs()
    yield
    monkeypatch.undo()
    sys.modules.pop("tba.evaluation.methods.held", None)
    for f in (schema.schema, schema.declarations):
        f.cache_clear()
    schema.register_configs()


def test_a_method_added_as_one_module_is_in_the_config_the_goals_table_and_fig17(evaluated, method_module, tmp_path):
    from tba.report import figures as report_figures
    from tba.report import runs

    cfg, _ = evaluated
    plain = compose_config("scale=tiny")
    assert "held" in plain.eval.methods and plain.eval.held_shift == 0.0  # its default membership, its setting
    assert "held" in compose_config("experiment=fig17").eval.methods
    with pytest.raises(ConfigCompositionException):  # a misspelt setting of its is an error, as any other
        compose_config("eval.held_shfit=0.1")
    c = tiny_pipeline_config(cfg.paths.cache, cfg.tracking.uri, "eval.tools=[T]", "eval.goals_per_tool=3",
                             "eval.methods=[plan,none,held]", "eval.held_shift=0.0", "experiment_name=fig17")
    c.stage = "evaluate"
    st = pipeline.run("evaluate", c, quiet=True)
    table = _table(c, st)
    held, none = (table[table.method == m].sort_values("goal").error_px.to_numpy() for m in ("held", "none"))
    assert len(held) == 3 and np.allclose(held, none)  # scored in the simulator: held still is doing nothing
    primary = runs.search(mlflow.MlflowClient(c.tracking.uri), c.tracking.experiment)
    curve = report_figures.curves(primary[primary.run_id == st.run.run_id], "fig17")
    assert report_figures.lines(set(curve.method)) == ["plan", "none", "held"]  # a dashed baseline line
    assert report_figures.success_vs_radius(tmp_path / "fig17.png", curve, "Fig. 17").stat().st_size > 0
