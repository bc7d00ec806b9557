"""The body and tools stages end to end at tiny scale: one split, caching, tracking, frozen body."""

from __future__ import annotations

import shutil

import mlflow
import numpy as np
import pytest
import torch

from tba import artifacts, cache, pipeline, tracking
from tba.artifacts import ArtifactError
from tba.config import ToolsBody
from tba.features import train as features_train
from tba.model import cells, decomposition, pb_phases, teacher
from tba.model import pb as pb_analysis
from tba.recording import entity_rows
from tba.sim import dataset, physics
from tba.stages import body as body_stage
from tests.conftest import tiny_pipeline_config


def _children(client, run_id: str) -> list:
    run = client.get_run(run_id)
    return client.search_runs([run.info.experiment_id], filter_string=f"tags.mlflow.parentRunId = '{run_id}'")


def test_tools_stage_runs_everything_upstream_and_logs_the_pb_space(tiny_pipeline):
    cfg, result = tiny_pipeline
    client = mlflow.MlflowClient(tracking_uri=cfg.tracking.uri)
    run = client.get_run(result.run_id)
    assert run.info.status == "FINISHED"
    m = tracking.run_metrics(client, result.run_id)
    # the logged silhouette is the one of the stored PB values (recomputed independently)
    assert m["pb.silhouette"] == pytest.approx(pb_analysis.silhouette(result.pb, result.tool))
    for t in ("bare", "I", "T", "L", "C"):
        assert m[f"pb.variance.{t}"] == pytest.approx(result.pb[result.tool == t].var(0, ddof=1).sum())
    assert result.pb.shape == (4 * 5, cfg.mtrnn.pb)  # 4 sequences per tool, 3 trained + 2 recognised
    assert list(result.role[result.tool == "L"]) == ["unseen"] * 4
    assert sorted(result.role[result.tool == "T"]) == ["heldout"] + ["train"] * 3
    assert {"pb.train_mse", "pb.heldout_mse", "pb.recognition_mse.unseen"} <= set(m)
    # what PB is asked to explain, before and after it is fitted: the shares of the trained
    # tools' feature errors add up, on the 3 motions every trained tool babbled; the after-PB
    # error is the one of the stored PB and Cs(0), recomputed here
    for when in ("before", "after"):
        assert sum(m[f"pb.residual.{when}.{p}_share"] for p in decomposition.PARTS) == pytest.approx(1.0)
        assert m[f"pb.residual.{when}.motions"] == 3 and 0 <= m[f"pb.residual.{when}.tool_share.T"] <= 1
    tr = result.role == "train"
    x = torch.cat([teacher.make(result.body.features.extractor, result.data[t].arrays, result.seq[tr & (result.tool == t)])
                   for t in ("bare", "I", "T")])
    res = pb_phases.feature_residuals(cfg, result.model, x, torch.from_numpy(result.cs0[tr]), torch.from_numpy(result.pb[tr]))
    assert m["pb.residual.after.mse"] == pytest.approx(float((res ** 2).mean()), rel=1e-5)
    # the forward model at each tool's PB is scored where the object moved as far as a goal's,
    # beside "it stays", on exactly those recognised rows
    rec = result.role != "train"
    px = np.stack([result.data[t].arrays["object_px"][k] for t, k in zip(result.tool[rec], result.seq[rec])])
    moved = np.linalg.norm(px[:, -1] - px[:, 0], axis=-1)
    for name, sel in (("unseen", result.role[rec] == "unseen"), ("tool.L", result.tool[rec] == "L")):
        sel = sel & (moved >= cfg.eval.min_displacement_px)
        assert m[f"pb.fidelity.{name}.sequences"] == sel.sum() > 0
        assert m[f"pb.fidelity.{name}.baseline.start_px"] == pytest.approx(float(np.median(moved[sel])))
        assert np.isfinite(m[f"pb.fidelity.{name}.final_px"])
    figures = {a.path for a in client.list_artifacts(result.run_id, "figures")}
    assert "figures/pb_pca.png" in figures
    text = open(client.download_artifacts(result.run_id, "tables/pb_variance.md")).read()
    assert "| L | recognised | 4 |" in text and "| T | trained | 4 |" in text
    rows = entity_rows(client.download_artifacts(result.run_id, "recordings/tools.rrd"))
    assert rows["/closed_loop/image"] == rows["/actual/image"] > 0
    # body ran nested in the tools run, features in body, babbling once per tool in features
    body_runs = [r for r in _children(client, result.run_id) if r.data.tags["tba.stage"] == "body"]
    assert len(body_runs) == 1
    bm = tracking.run_metrics(client, body_runs[0].info.run_id)
    assert {"body.heldout_mse", "body.baseline.hold_prefix_mse", "body.heldout_mse.full_fit_open_loop"} <= set(bm)
    # training lowers its own loss (the logged curve, the training mode throughout); the
    # held-out comparison with the mean sequence is tests/test_body_model.py's
    curve = client.get_metric_history(body_runs[0].info.run_id, "body.curve.loss")
    loss = [m.value for m in sorted(curve, key=lambda m: m.step)]
    assert len(loss) >= 2 and loss[-1] < 0.99 * loss[0], loss
    # the body babbles its own bare-hand motions (mtrnn.body_motions=own) beside the features
    below_body = _children(client, body_runs[0].info.run_id)
    assert sorted(r.data.tags["tba.stage"] for r in below_body) == ["babble", "features"]
    features_runs = [r for r in below_body if r.data.tags["tba.stage"] == "features"]
    babble_runs = _children(client, features_runs[0].info.run_id)
    assert sorted(r.data.tags["tba.tool"] for r in babble_runs) == sorted(["bare", "I", "T", "L", "C"])
    every_babble_run = client.search_runs([run.info.experiment_id], filter_string="tags.`tba.stage` = 'babble'")
    mine = [r for r in every_babble_run if r.data.tags.get("mlflow.parentRunId") == features_runs[0].info.run_id]
    assert len(mine) == 5  # each tool babbled (or read) once for the whole pipeline


@pytest.mark.parametrize("recipe", ["default", "gru_with_tools"])
def test_the_tools_phase_leaves_the_body_stages_weights_as_they_were_and_tunes_them_only_when_asked(
        tiny_pipeline, monkeypatch, recipe):
    base, _ = tiny_pipeline
    cfg = tiny_pipeline_config(base.paths.cache, base.tracking.uri, f"mtrnn={recipe}")
    body = pipeline.run("body", cfg, quiet=True)
    stored = body.path.read_bytes()
    calls = []
    from tba.model import fit

    real_fit = fit.fit

    def spy(model, teacher, cs0, pb, train, *args, **kwargs):  # the real training, with weight snapshots
        names = (*cells.body_weights(model), "V")
        before = {k: model.get_parameter(k).detach().clone() for k in names}
        out = real_fit(model, teacher, cs0, pb, train, *args, **kwargs)
        calls.append({k: torch.equal(v, model.get_parameter(k)) for k, v in before.items()})
        return out

    monkeypatch.setattr(fit, "fit", spy)
    c = cfg.copy()
    c.mtrnn.pb_epochs = 61  # a new tools entry: PB training runs again (body is a cache hit)
    pipeline.run("tools", c, quiet=True)
    assert len(calls) >= 3  # PB training, recognition, prefix recognition
    body_kept = [all(v for k, v in call.items() if k != "V") for call in calls]
    if cfg.mtrnn.tools_body == ToolsBody.tuned:  # the first phase tunes the body beside PB; recognition keeps it
        assert not body_kept[0] and all(body_kept[1:])
    else:
        assert all(body_kept)
    assert any(not call["V"] for call in calls)  # ... while the PB weights did learn
    assert body.path.read_bytes() == stored  # the body stage's own entry is never touched


def test_a_cache_hit_redoes_no_work_and_babbles_nothing(tiny_pipeline, monkeypatch):
    cfg, result = tiny_pipeline
    from tba.features import extractor as fx
    from tba.model import fit
    from tba.sim import babble as sim_babble

    calls = []
    for module, name in ((fit, "fit"), (fx, "extract"), (sim_babble, "simulate")):
        real = getattr(module, name)
        monkeypatch.setattr(module, name, lambda *a, _n=name, _r=real, **k: calls.append(_n) or _r(*a, **k))
    again = pipeline.run("tools", cfg, quiet=True)
    assert calls == []
    assert again.cache_hit and again.cache_key == result.cache_key and np.array_equal(again.pb, result.pb)
    client = mlflow.MlflowClient(tracking_uri=cfg.tracking.uri)
    assert _children(client, again.run_id) == []  # no upstream stage ran
    hit = client.get_run(again.run_id)
    assert hit.data.tags["tba.cache_hit"] == "true"
    stage_metrics = lambda run: {k: v for k, v in tracking.run_metrics(client, run.info.run_id).items()  # noqa: E731
                                 if not k.startswith("run.")}
    assert stage_metrics(hit) == stage_metrics(client.get_run(result.run_id))
    # what the hit itself cost: a fraction of the computation it replaces
    assert hit.data.metrics["run.cpu_seconds"] < client.get_run(result.run_id).data.metrics["run.cpu_seconds"]
    assert {a.path for a in client.list_artifacts(again.run_id, "figures")} == {"figures/pb_pca.png"}


@pytest.fixture(scope="module")
def split_cache(tmp_path_factory) -> str:
    # one cache for the three selections below: the later ones find the babbling, features (and
    # a body) the first computed, as a sweep over selections would; the splits are checked either way
    return str(tmp_path_factory.mktemp("splits") / "cache")


@pytest.mark.parametrize("select,body_motions,body_select,recipe", [
    ("all", "shared", "all", "default"), ("contact", "shared", "all", "default"), ("contact", "own", "contact", "default"),
    ("all", "own", "all", "with_tools"),  # with_tools: the body's weights learn from the trained tools too
    ("all", "own", "all", "lstm"),  # a gated body: the same split whatever the cell
    ("contact", "own", "contact", "gru_with_tools")])  # gated and tuned on the trained tools
def test_no_sequence_is_held_out_in_one_stage_and_trained_on_in_another(make_cfg, split_cache, select, body_motions,
                                                                        body_select, recipe):
    cfg = make_cfg("stage=tools", f"mtrnn={recipe}", f"paths.cache={split_cache}", f"babble.select={select}",
                   f"mtrnn.body_motions={body_motions}", f"mtrnn.body_select={body_select}",
                   "mtrnn.recognize_tools=[L]", "features.eval_tools=[L]", "babble.sequences_per_pose=8",
                   "split.heldout_fraction=0.3", "mtrnn.pb_epochs=5", "mtrnn.body_epochs=5",
                   "mtrnn.recognition_epochs=5", "features.adam.epochs=1")
    tools = pipeline.run("tools", cfg, quiet=True)
    body, feat = tools.body, tools.body.features
    for t in ("bare", "I", "T"):  # a contact selection actually selects
        kept = len(dataset.selected(feat.data[t].arrays, cfg.babble))
        assert 0 < kept < 16 or select == "all"
    f_train, f_held = features_train.split(cfg, feat.arrays)
    used = {  # tool -> stage -> (trained on, held out)
        t: {"features": (set(f_train[t]), set(f_held[t])),
            "tools": (set(tools.seq[(tools.tool == t) & (tools.role == "train")]),
                      set(tools.seq[(tools.tool == t) & (tools.role == "heldout")]))}
        for t in ("bare", "I", "T")}
    if body_motions == "shared":  # the body learns from the tools' bare-hand data set
        assert body.data.path == feat.data["bare"].path
        used["bare"]["body"] = (set(body.train), set(body.heldout))
    else:  # its own babbling: motions no tool's data set has
        assert not np.isin(body.data.arrays["waypoints"][:, 1:], feat.data["bare"].arrays["waypoints"][:, 1:]).any()
    for t, stages in used.items():
        trained = set().union(*(tr for tr, _ in stages.values()))
        held = set().union(*(he for _, he in stages.values()))
        assert trained and held and not trained & held, (t, stages)
    # the unseen tool is only ever recognised: no weight, the body's included, learns from it
    assert not (tools.role[tools.tool == "L"] == "train").any()
    left = dict(pipeline.load("body", cfg).model.named_parameters())  # the body as the body stage left it
    tuned = any(not torch.equal(getattr(tools.model, k), left[k]) for k in cells.body_weights(tools.model))
    assert tuned == (cfg.mtrnn.tools_body == ToolsBody.tuned)
    # the body learns within its own selection (mtrnn.body_select), whatever PB is fitted on
    kept = set(dataset.selected(body.data.arrays, body_stage.selection(cfg)))
    learnt = set(body.train) | set(body.heldout)
    assert learnt <= kept
    # with contact-only PB and body_select=all the body learns from motions PB never sees
    dropped = set(range(len(body.data.arrays["joints"]))) - set(dataset.selected(body.data.arrays, cfg.babble))
    assert bool(learnt & dropped) == (select == "contact" and body_select == "all")


def test_cache_keys_keep_the_order_of_tools_and_a_hit_checks_what_it_holds(tiny_pipeline, make_cfg):
    cfg, result = tiny_pipeline
    swapped = cfg.copy()
    swapped.mtrnn.recognize_tools = ["C", "L"]
    assert pipeline.key("tools", swapped) != result.cache_key
    # an entry whose contents disagree with the config is refused, naming what differs
    arrays, meta = artifacts.load_arrays(result.path)
    tampered = cfg.copy()
    tampered.paths.cache = str(result.path.parents[3] / "tampered")
    target = cache.entry(tampered.paths.cache, "tools", pipeline.key("tools", tampered)) / "tools.npz"
    artifacts.save_arrays(target, arrays, {**meta, "unseen": ["C", "L"]})
    for name in ("features", "body", "babble", "extractor"):  # the upstream entries, shared by copying
        shutil.copytree(result.path.parents[2] / name, target.parents[2] / name, dirs_exist_ok=True)
    with pytest.raises(ArtifactError, match=r"holds unseen=\['C', 'L'\] but the config asks for \['L', 'C'\]"):
        pipeline.run("tools", tampered, quiet=True)


def test_the_body_key_is_built_from_what_determines_the_body_only(make_cfg):
    base = pipeline.key("body", make_cfg("stage=tools"))
    # babble.select is the Fig. 13 / 14 condition PB is fitted in: both conditions share one body
    for later in ("babble.select=contact", "mtrnn.pb_epochs=7", "mtrnn.recognize_tools=[L]", "mtrnn.tools_cs0=learn",
                  "tracking.record_sequences=1", "features.eval_tools=[C]", "mtrnn.record_sequences=0",
                  "babble.workers=2"):
        assert pipeline.key("body", make_cfg("stage=tools", later)) == base, later
    for own in ("mtrnn.fast=7", "split.seed=3", "mtrnn.body_select=contact", "seed=1", "features.adam.epochs=4",
                "mtrnn.joint_weight=2", "mtrnn.feedback_features=0.5", "mtrnn.body_sequences=8", "mtrnn.body_batch=2",
                "mtrnn.select_every=10"):
        assert pipeline.key("body", make_cfg("stage=tools", own)) != base, own


def test_a_tuned_tools_phase_fits_the_tools_better_and_stores_the_weights_it_changed(tiny_pipeline):
    cfg, frozen = tiny_pipeline
    body = pipeline.run("body", cfg, quiet=True)
    stored, learnt = body.path.read_bytes(), body.model.W.detach().clone().numpy()
    c = cfg.copy()
    c.mtrnn.tools_body = "tuned"
    tuned = pipeline.run("tools", c, quiet=True)
    assert tuned.cache_key != frozen.cache_key
    # W and b moved, the body's own entry did not; the tools entry keeps what the phase made
    arrays, _ = artifacts.load_arrays(tuned.path, what="tools result")
    assert not np.array_equal(arrays["W"], learnt) and np.array_equal(tuned.model.W.detach().numpy(), arrays["W"])
    assert body.path.read_bytes() == stored and "W" not in artifacts.load_arrays(frozen.path, what="tools result")[0]
    # what PB is asked to explain is measured on the body before tuning: the frozen run's numbers
    assert tuned.metrics["pb.residual.before.mse"] == pytest.approx(frozen.metrics["pb.residual.before.mse"])
    # weights that also learn fit the tools' training sequences better than PB alone
    assert tuned.metrics["pb.train_mse"] < frozen.metrics["pb.train_mse"]
    # a cache hit puts the tuned weights back into the model it hands on
    again = pipeline.run("tools", c, quiet=True)
    assert again.cache_hit and np.array_equal(again.model.W.detach().numpy(), arrays["W"])


def test_pb_per_tool_gives_each_trained_tool_one_pb_and_scores_only_the_recognised_rows(tiny_pipeline):
    cfg, per_sequence = tiny_pipeline
    c = cfg.copy()
    c.mtrnn.pb_per = "tool"
    r = pipeline.run("tools", c, quiet=True)
    assert r.cache_key != per_sequence.cache_key
    tr = r.role == "train"
    shared = {t: r.pb[tr & (r.tool == t)] for t in ("bare", "I", "T")}
    for t, v in shared.items():  # one PB per trained tool, its training rows share it ...
        assert np.array_equal(v, np.broadcast_to(v[0], v.shape)), t
    assert len({v[0].tobytes() for v in shared.values()}) == 3  # ... and the tools' differ
    # recognition stays per sequence: held-out rows get their own PB, not their tool's
    held = r.role == "heldout"
    assert not any(np.array_equal(p, shared[t][0]) for p, t in zip(r.pb[held], r.tool[held]))
    # the training rows separate by construction: no score counts them
    m = r.metrics
    assert "pb.silhouette.trained" not in m and "pb.same_motion_ratio.trained" not in m
    rec = r.role != "train"
    assert m["pb.silhouette"] == pytest.approx(pb_analysis.silhouette(r.pb[rec], r.tool[rec]))
    assert m["pb.centroid_distance.L.I"] == pytest.approx(
        float(np.linalg.norm(r.pb[r.tool == "L"].mean(0) - shared["I"][0])))
    n_held = int((held & (r.tool == "T")).sum())
    text = open(mlflow.MlflowClient(tracking_uri=cfg.tracking.uri).download_artifacts(r.run_id, "tables/pb_variance.md")).read()
    assert f"| T | trained | {n_held} |" in text  # the variance table counts the same rows
    # a plan (and the forward-model score) starts a trained tool at its one PB, an unseen one at its centroid
    start = pb_phases.tool_pb(pb_phases.Fitted(None, None, torch.from_numpy(r.pb), r.tool, r.seq, r.role, {}, [])).numpy()
    assert np.allclose(start[r.tool == "I"], shared["I"][0]) and np.allclose(start[r.tool == "L"], r.pb[r.tool == "L"].mean(0))


def test_each_tools_cs0_mode_gives_cs0_as_documented(tiny_pipeline):
    cfg, shared = tiny_pipeline  # the default: one Cs(0) per motion, shared by every tool's sequence of it
    assert cfg.mtrnn.tools_cs0 == "shared"
    tr = shared.role == "train"
    motions = np.unique(shared.seq[tr])
    assert len(motions) < tr.sum()  # several tools' sequences of one motion ...
    for k in motions:
        assert np.allclose(shared.cs0[tr & (shared.seq == k)], shared.cs0[tr & (shared.seq == k)][0])  # ... one Cs(0)
    for mode in ("learn", "body"):
        c = cfg.copy()
        c.mtrnn.tools_cs0 = mode
        r = pipeline.run("tools", c, quiet=True)
        same = [np.allclose(r.cs0[r.seq == k], r.cs0[r.seq == k][0]) for k in motions]
        # learn: each sequence its own Cs(0); body: the bare-hand twin's, the same for every tool
        assert (not any(same)) if mode == "learn" else all(same), mode
        assert {"pb.same_motion_ratio.trained", "pb.heldout_mse.no_pb", "pb.centroid_distance.L.I"} <= set(r.metrics)


def test_purposeful_selection_keeps_distinctive_touches_and_real_pushes(make_cfg):
    cfg = make_cfg("tool=T", "babble.select=contact", "babble.select_min_px=4")
    arrays = pipeline.run("babble", cfg, quiet=True).arrays
    arrays["contact_parts"][:] = 0
    arrays["object_px"][:] = 10.0
    arrays["contact_parts"][0, 3] = physics.part_bit("tool_1")  # the crossbar grazed it: kept
    arrays["contact_parts"][1, 3] = physics.part_bit("tool_0")  # the shaft pushed it 5 px: kept
    arrays["object_px"][1, -1] += [3.0, 4.0]
    arrays["contact_parts"][2, 3] = physics.part_bit("hand")  # the hand nudged it 1 px: not kept
    arrays["object_px"][2, -1] += [1.0, 0.0]
    arrays["contact"] = arrays["contact_parts"] > 0  # sequence 3 never touched it
    assert list(dataset.selected(arrays, cfg.babble)) == [0, 1]
    assert list(dataset.selected(arrays, None)) == [0, 1, 2, 3]
    train, held = dataset.partition(arrays, cfg.split, cfg.babble)
    assert set(train) | set(held) == {0, 1}
    # for the bare hand, the hand is the distinctive part: any touch is purposeful
    arrays["tool_segments"] = np.int16(0)
    arrays["contact_parts"][arrays["contact"]] = physics.part_bit("hand")
    assert list(dataset.selected(arrays, cfg.babble)) == [0, 1, 2]


def test_a_body_loads_from_its_run_id_alone_and_reproduces_its_held_out_error(tiny_pipeline):
    from tba.features import extractor as fx
    from tba.model import fit, recognition

    cfg, result = tiny_pipeline
    client = mlflow.MlflowClient(tracking_uri=cfg.tracking.uri)
    body_run = next(r for r in _children(client, result.run_id) if r.data.tags["tba.stage"] == "body")
    features_run = next(r for r in _children(client, body_run.info.run_id) if r.data.tags["tba.stage"] == "features")
    mlflow.set_tracking_uri(cfg.tracking.uri)  # what a user of the store sets (or MLFLOW_TRACKING_URI)
    try:
        body = mlflow.pytorch.load_model(f"runs:/{body_run.info.run_id}/body")  # the documented one-liner
        ex = fx.load(mlflow.artifacts.download_artifacts(f"runs:/{features_run.info.run_id}/model/extractor.npz"))
        tuned = mlflow.pytorch.load_model(f"runs:/{result.run_id}/body")
    finally:
        mlflow.set_tracking_uri(None)
    # the body's held-out error, whole-sequence Cs(0) then open loop, from the run's model and
    # extractor and the babbling alone
    stored = pipeline.load("body", cfg)
    held_x = teacher.make(ex, stored.data.arrays, stored.heldout)
    m = cfg.mtrnn
    full = recognition.recognise(body, held_x, m.recognition_epochs, m.pb_lr, fit.training_feedback(m, body.sizes),
                                 with_pb=False, label="recognition (held out)")
    again = fit.mse(body, held_x, full.cs0, torch.zeros(len(held_x), body.sizes.pb), 0.0)
    logged = tracking.run_metrics(client, body_run.info.run_id)["body.heldout_mse.full_fit_open_loop"]
    assert again == pytest.approx(logged, rel=1e-4)
    # the tools run's model is the body PB drives, its V the tools phase's
    assert torch.equal(tuned.V, torch.from_numpy(result.V))
    # the body run names what it learnt from: the extractor and its bare-hand babbling, by cache key
    used = {d.dataset.name: d.dataset for d in client.get_run(body_run.info.run_id).inputs.dataset_inputs}
    assert set(used) == {"features", "babble-bare"}
    assert used["features"].digest == features_run.data.tags["tba.extractor_key"] == stored.features.cache_key
    assert used["babble-bare"].digest == stored.data.cache_key
