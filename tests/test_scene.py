"""The scene composes from config for every tool, and the camera sees what matters."""

from __future__ import annotations

import math
from pathlib import Path

import mujoco
import numpy as np
import pytest

from tba.cli import CONF_DIR
from tba.sim import physics
from tba.sim.scene import compile_scene

TOOLS = sorted(p.stem for p in (Path(CONF_DIR) / "tool").glob("*.yaml"))


def test_all_seven_tools_are_shipped():
    assert set(TOOLS) == {"bare", "I", "T", "L", "J", "Y", "C"}


@pytest.mark.parametrize("tool", TOOLS)
def test_scene_builds_for_every_tool_and_the_camera_sees_object_and_hand(make_cfg, tool):
    cfg = make_cfg(f"tool={tool}")
    sim = physics.make_sim(compile_scene(cfg.scene, cfg.tool), cfg.scene)
    m, d = sim.model, sim.data
    tool_geoms = [m.geom(i).name for i in range(m.ngeom) if m.geom(i).name.startswith("tool_")]
    assert len(tool_geoms) == len(cfg.tool.segments)
    assert m.nu == 3 and m.njnt == 7 + 1  # seven arm joints (three driven) and the object's free joint
    for pose in cfg.babble.initial_poses:
        mujoco.mj_resetData(m, d)
        d.qpos[sim.moving_qpos] = pose
        mujoco.mj_forward(m, d)
        image = physics.render_gray(sim).astype(float)
        assert image.shape == (cfg.scene.camera.height, cfg.scene.camera.width)
        for name in ["object", "hand", *tool_geoms]:
            u, v = physics.project(sim, d.geom_xpos[m.geom(name).id])
            assert 0 <= u < sim.width and 0 <= v < sim.height, f"{name} is outside the image"
        u, v = physics.project(sim, d.geom_xpos[m.geom("object").id]).astype(int)
        desk = np.median(image)
        assert image[v, u] > desk + 40, "the object's pixel should stand out against the desk"


def test_tool_segments_are_placed_in_the_hand_frame_as_configured(make_cfg):
    cfg = make_cfg("tool=T")
    m = mujoco.MjModel.from_xml_string(compile_scene(cfg.scene, cfg.tool))
    stick, bar = m.geom("tool_0"), m.geom("tool_1")
    grip_x = cfg.scene.arm.hand_length / 2
    shaft, cross = cfg.tool.segments
    # the stick runs along the hand's x: its centre half its length out from the grip point
    assert stick.pos[0] == pytest.approx(grip_x + shaft.length / 2) and stick.pos[1] == pytest.approx(0.0)
    assert stick.size[0] == pytest.approx(shaft.length / 2) and stick.size[1] == pytest.approx(shaft.width / 2)
    # the crossbar starts at (L, -l/2) and runs l at 90 degrees: centred on the tip
    assert cross.y == pytest.approx(-cross.length / 2) and cross.angle == 90
    assert bar.pos[0] == pytest.approx(grip_x + shaft.length) and bar.pos[1] == pytest.approx(0.0)
    assert abs(bar.quat[0]) == pytest.approx(math.cos(math.pi / 4))
    # both at the configured height above the desk, below the object's top
    z_world = bar.pos[2] + cfg.scene.arm.shoulder[2]
    assert z_world == pytest.approx(cfg.tool.height) and z_world < cfg.scene.object.height


def test_projection_matches_the_rendered_object(make_cfg):
    cfg = make_cfg("tool=bare")
    sim = physics.make_sim(compile_scene(cfg.scene, cfg.tool), cfg.scene)
    m, d = sim.model, sim.data
    pose = cfg.babble.initial_poses[1]  # arm right of the object: nothing else bright near it
    d.qpos[sim.moving_qpos] = pose
    mujoco.mj_forward(m, d)
    without = physics.render_gray(sim).astype(float)
    m.geom_rgba[m.geom("object").id, 3] = 0.0  # hide the object: the difference is the object alone
    with_hidden = physics.render_gray(sim).astype(float)
    diff = without - with_hidden
    vs, us = np.nonzero(diff > 1)
    centroid = np.array([np.average(us + 0.5, weights=diff[vs, us]), np.average(vs + 0.5, weights=diff[vs, us])])
    top = d.geom_xpos[m.geom("object").id] + [0, 0, cfg.scene.object.height / 2]
    centre = physics.project(sim, d.geom_xpos[m.geom("object").id])
    # the camera sees the cylinder's side and top: its image lies between centre and top
    assert np.linalg.norm(centroid - centre) < 1.0
    assert np.linalg.norm(centroid - physics.project(sim, top)) < 1.5
