"""Babbling: trajectories, determinism, physics, and the data set file."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from tba import pipeline
from tba.sim import babble, dataset, physics
from tba.sim.scene import compile_scene
from tba.sim.trajectory import quintic, reference


def test_quintic_legs_start_and_end_at_rest():
    points = np.array([[0.0, 1.0, 0.0], [-1.0, 0.5, 0.8], [0.2, 1.8, -0.9]])
    duration, dt = 6.0, 1e-4
    t = np.arange(0, duration + dt / 2, dt)
    q = reference(points, t, duration)
    vel = np.gradient(q, dt, axis=0)
    acc = np.gradient(vel, dt, axis=0)
    for when in (0.0, duration / 2, duration):  # both ends and the via pose
        i = int(round(when / dt))
        assert np.abs(vel[max(i - 1, 0):i + 2]).max() < 1e-3
        assert np.abs(acc[max(i - 2, 0):i + 3]).max() < 0.1
    assert np.allclose(q[0], points[0]) and np.allclose(q[-1], points[-1])
    assert np.allclose(reference(points, np.array([duration / 2]), duration)[0], points[1])
    # a quintic leg never overshoots its end poses
    assert np.all(q.min(0) >= points.min(0) - 1e-12) and np.all(q.max(0) <= points.max(0) + 1e-12)
    assert quintic(np.array([0.5]))[0] == pytest.approx(0.5)


def test_babbling_starts_and_ends_at_rest_within_joint_ranges(make_cfg):
    cfg = make_cfg("tool=I", "babble.samples=30")
    data = babble.simulate(cfg)
    moving = [j for j in cfg.scene.arm.joints if j.moving]
    lo = np.array([j.range[0] for j in moving])
    hi = np.array([j.range[1] for j in moving])
    assert np.all(data["joints"] >= lo) and np.all(data["joints"] <= hi)
    assert np.all(data["waypoints"][:, 1:] >= np.array(cfg.babble.pose_low))
    assert np.all(data["waypoints"][:, 1:] <= np.array(cfg.babble.pose_high))
    # first sample: the configured initial pose; last: the final random pose, reached and held
    initial = np.array(cfg.babble.initial_poses)[data["pose_index"]]
    assert np.allclose(data["joints"][:, 0], initial, atol=0.02)
    assert np.allclose(data["joints"][:, -1], data["waypoints"][:, -1], atol=0.03)
    assert np.allclose(data["targets"][:, -1], data["waypoints"][:, -1], atol=1e-6)
    assert np.abs(data["joints"] - data["targets"]).max() < 0.1  # the servos track the quintics
    assert np.all(data["object_pos"][:, 0, 2] == pytest.approx(cfg.scene.object.height / 2, abs=2e-3))


def test_both_initial_poses_are_babbled_and_sequences_differ(make_cfg):
    cfg = make_cfg("tool=bare")
    points, pose, starts = babble.plan(cfg)
    assert list(pose) == [0, 0, 1, 1]
    assert not np.allclose(points[0, 1:], points[1, 1:])
    # the object starts anywhere in its region, a different place for each sequence
    centre, spread = np.array(cfg.scene.object.pos), np.array(cfg.babble.object_spread)
    assert np.all(np.abs(starts - centre) <= spread) and len(np.unique(starts[:, 0])) == len(starts)
    # the tool is not in the seed: the same seed moves the arm (and starts the object) the same way
    same = babble.plan(make_cfg("tool=T"))
    assert np.array_equal(points, same[0]) and np.array_equal(starts, same[2])
    assert not np.array_equal(points, babble.plan(make_cfg("tool=bare", "seed=1"))[0])


def test_same_config_and_seed_give_a_byte_identical_data_set(make_cfg, tmp_path):
    a = pipeline.run("babble", make_cfg("tool=T", f"paths.cache={tmp_path / 'a'}"), quiet=True)
    b = pipeline.run("babble", make_cfg("tool=T", f"paths.cache={tmp_path / 'b'}"), quiet=True)
    assert not a.cache_hit and not b.cache_hit and a.path != b.path
    assert a.path.read_bytes() == b.path.read_bytes()
    c = pipeline.run("babble", make_cfg("tool=T", "seed=7", f"paths.cache={tmp_path / 'c'}"), quiet=True)
    assert c.cache_key != a.cache_key
    assert not np.array_equal(c.arrays["joints"], a.arrays["joints"])


def test_parallel_workers_give_the_single_process_result(make_cfg):
    one = babble.simulate(make_cfg("tool=T", "babble.workers=1"))
    two = babble.simulate(make_cfg("tool=T", "babble.workers=2", "babble.chunk=1"))
    for key in one:
        if key != "seconds":
            assert np.array_equal(one[key], two[key]), key


def test_the_object_moves_when_the_tool_is_driven_through_it(make_cfg):
    cfg = make_cfg("tool=T", "babble.samples=30")
    sim = physics.make_sim(compile_scene(cfg.scene, cfg.tool), cfg.scene)
    left, right = np.array(cfg.babble.initial_poses)
    through = physics.run_sequence(sim, np.stack([right, left]), cfg.babble, cfg.scene)  # sweep across it
    shift = np.linalg.norm(through["object_px"][-1] - through["object_px"][0])
    assert through["contact"].any()
    assert shift >= 1.0, f"the object moved only {shift:.2f} px"
    assert through["object_pos"][-1, 2] > 0  # still on the desk
    # the hand pulled back towards the body stays clear: no contact, no motion
    clear = np.array([[-0.2, 2.3, 0.0], [-0.6, 2.3, 0.0]])
    away = physics.run_sequence(sim, clear, cfg.babble, cfg.scene)
    assert not away["contact"].any()
    assert np.linalg.norm(away["object_px"][-1] - away["object_px"][0]) < 0.05


def test_data_set_file_loads_without_pickle_and_keeps_its_config(make_cfg):
    result = pipeline.run("babble", make_cfg("tool=I"), quiet=True)
    with np.load(result.path, allow_pickle=False) as npz:
        assert set(dataset.SCHEMA) <= set(npz.files)
        assert npz["images"].dtype == np.uint8 and npz["images"].shape == (4, 10, 24, 32)
    arrays, meta = dataset.load(result.path)
    assert meta["format"] == "tba.babble" and meta["tool"] == "I"
    assert meta["config"]["tool"]["name"] == "I" and meta["config"]["babble"]["samples"] == 10
    assert meta["joint_names"] == ["shoulder_yaw", "elbow", "wrist_yaw"]
    assert (result.path.parent / "outputs" / "dataset" / "config.yaml").read_text().count("sequences_per_pose: 2") == 1


def test_rerunning_a_finished_stage_is_a_cache_hit(make_cfg):
    first = pipeline.run("babble", make_cfg("tool=bare"), quiet=True)
    mtime = first.path.stat().st_mtime_ns
    # worker count and chunk size only change speed: still the same entry
    again = pipeline.run("babble", make_cfg("tool=bare", "babble.workers=2", "babble.chunk=3"), quiet=True)
    assert again.cache_hit and again.path == first.path and again.cache_key == first.cache_key
    assert first.path.stat().st_mtime_ns == mtime
    assert np.array_equal(again.arrays["images"], first.arrays["images"])
    changed = pipeline.run("babble", make_cfg("tool=bare", "babble.samples=11"), quiet=True)
    assert not changed.cache_hit and changed.cache_key != first.cache_key


def test_the_data_set_summary_counts_touches_and_moves_per_sequence():
    n, t = 4, 5
    arrays = {"joints": np.zeros((n, t, 3)), "targets": np.zeros((n, t, 3)), "contact": np.zeros((n, t), bool),
              "object_px": np.zeros((n, t, 2)), "object_pos": np.ones((n, t, 3)), "pose_index": np.array([0, 0, 1, 1])}
    arrays["contact_parts"] = np.zeros((n, t), np.uint16)
    arrays["contact"][1, 2], arrays["contact_parts"][1, 2] = True, 4  # one of four touched it (crossbar) ...
    arrays["object_px"][1, -1] = [3.0, 4.0]  # ... and pushed it 5 px
    arrays["object_px"][2, -1] = [0.5, 0.0]  # another drifted 0.5 px: not "moved"
    arrays["object_pos"][3, -1, 2] = -0.5  # and one fell off the desk
    m = dataset.summarize(arrays)
    assert m["babble.contact_fraction"] == 0.25 and m["babble.moved_fraction"] == 0.25
    assert m["babble.contact_fraction.pose0"] == 0.5 and m["babble.contact_fraction.pose1"] == 0.0
    assert m["babble.median_displacement_px"] == 0.25 and m["babble.off_desk_fraction"] == 0.25
    assert m["babble.distinctive_contact_fraction"] == 0.25 and m["babble.hand_contact_fraction"] == 0.0


def test_a_touch_of_the_crossbar_is_recorded_as_the_crossbar(make_cfg):
    cfg = make_cfg("tool=T", "babble.samples=6")
    sim = physics.make_sim(compile_scene(cfg.scene, cfg.tool), cfg.scene)
    m, d = sim.model, sim.data
    start = np.array(cfg.babble.initial_poses[1])
    turned = start + [0.0, 0.0, 0.7]  # the wrist swings the crossbar's far end round

    def bar_end(pose):
        d.qpos[sim.moving_qpos] = pose
        mujoco.mj_kinematics(m, d)
        g = m.geom("tool_1").id
        return d.geom_xpos[g] + d.geom_xmat[g].reshape(3, 3)[:, 0] * m.geom_size[g, 0]

    e0, e1 = bar_end(start), bar_end(start + [0.0, 0.0, 0.1])
    ahead = (e1 - e0) / np.linalg.norm(e1 - e0)  # where the bar's end moves first
    object_xy = (e0 + ahead * (cfg.scene.object.radius + 0.03))[:2]
    steps, controls = physics.timing(cfg.babble, cfg.scene)
    setpoints = np.repeat(turned[None], (cfg.babble.samples - 1) * controls, axis=0)
    out = physics.run_setpoints(sim, start, setpoints, cfg.babble, cfg.scene, object_xy)
    parts = np.bitwise_or.reduce(out["contact_parts"])
    assert parts & physics.part_bit("tool_1"), "the crossbar should have hit the object"
    assert not parts & (physics.part_bit("tool_0") | physics.part_bit("hand"))
    assert np.linalg.norm(out["object_pos"][-1, :2] - object_xy) > 0.01  # and pushed it


def test_replaying_a_motion_from_its_samples_reaches_the_same_outcome(make_cfg):
    # the execution path of generated motions: only the T joint samples, interpolated to
    # servo set-points, drive the arm; a babbled motion replayed so must push the object
    # where the original did. At the paper's 30 samples (the tiny scale's 10 squeeze each
    # motion into 2 s, whose fast pushes a replay reproduces only to about 1 px)
    cfg = make_cfg("tool=T", "babble.sequences_per_pose=4", "babble.samples=30")
    data = babble.simulate(cfg)
    sim = physics.make_sim(compile_scene(cfg.scene, cfg.tool), cfg.scene)
    _, controls = physics.timing(cfg.babble, cfg.scene)
    moved = 0
    for i in range(len(data["joints"])):
        samples = data["joints"][i].astype(np.float64)
        setpoints = physics.sample_setpoints(samples, cfg.babble, cfg.scene)
        assert np.allclose(setpoints[controls - 1::controls], samples[1:])  # through every sample
        out = physics.run_setpoints(sim, samples[0], setpoints, cfg.babble, cfg.scene, data["object_pos"][i, 0, :2])
        assert np.linalg.norm(out["object_px"][-1] - data["object_px"][i, -1]) < 0.5, i
        moved += np.linalg.norm(data["object_px"][i, -1] - data["object_px"][i, 0]) >= 1
    assert moved > 0  # the check covered pushes, not only an object left alone
    with pytest.raises(ValueError, match="joint samples of shape"):
        physics.sample_setpoints(samples[:-1], cfg.babble, cfg.scene)


def test_an_episode_stopped_at_a_sample_is_the_whole_episodes_prefix_bit_for_bit(make_cfg):
    # re-planning looks at what a motion did up to sample s; stopping there must show exactly
    # what running the whole motion shows up to there, pushes included
    cfg = make_cfg("tool=T", "babble.sequences_per_pose=2")
    data = babble.simulate(cfg)
    sim = physics.make_sim(compile_scene(cfg.scene, cfg.tool), cfg.scene)
    s = cfg.babble.samples // 2
    i = int(np.argmax(np.linalg.norm(data["object_px"][:, s] - data["object_px"][:, 0], axis=-1)))  # the most pushed
    samples = data["joints"][i].astype(np.float64)
    setpoints = physics.sample_setpoints(samples, cfg.babble, cfg.scene)
    whole = physics.run_setpoints(sim, samples[0], setpoints, cfg.babble, cfg.scene, data["object_pos"][i, 0, :2])
    part = physics.run_setpoints(sim, samples[0], setpoints, cfg.babble, cfg.scene, data["object_pos"][i, 0, :2],
                                 until=s)
    assert np.linalg.norm(part["object_px"][-1] - part["object_px"][0]) > 0.5  # the prefix moved the object
    for k in ("images", "joints", "object_px", "contact_parts"):
        assert len(part[k]) == s + 1 and np.array_equal(part[k], whole[k][: s + 1]), k
    with pytest.raises(ValueError, match="stops at a sample"):
        physics.run_setpoints(sim, samples[0], setpoints, cfg.babble, cfg.scene, until=cfg.babble.samples)
