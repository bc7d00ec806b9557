"""The desk scene, composed from config with dm_control.mjcf.

Humanoid upper body behind a desk: a torso, a head carrying the camera, and a right arm
of three links with seven hinge joints (shoulder yaw/pitch/roll, elbow, forearm roll,
wrist yaw/pitch). The config marks which joints move; the others are held at a fixed
angle by equality constraints. Legs are replaced by the torso box reaching below the desk
and the left arm is absent. The arm moves in a horizontal plane above the desk so its
links pass over the object; only the hand, which hangs down, and the tool touch it.

World frame: x forward from the robot, y to its left, z up; the desk's top is z = 0.
"""

from __future__ import annotations

import functools
import math

import numpy as np
from dm_control import mjcf
from omegaconf import OmegaConf

from tba.config import ConfigError
from tba.sim.tools import segment_boxes, validate_tool

# Collision bits: static scenery (desk, floor) collides with the object, the object with
# hand and tool; arm links, torso and head collide with nothing, so the arm sweeps freely.
SCENERY = dict(contype=1, conaffinity=0)
OBJECT = dict(contype=2, conaffinity=1)
EFFECTOR = dict(contype=0, conaffinity=2)
GHOST = dict(contype=0, conaffinity=0)
LINKS = ("upper_arm", "forearm", "hand")
EFFECTOR_PREFIXES = ("hand", "tool")  # geom names of what may touch the object


def _rgba(gray: float) -> list[float]:
    return [gray, gray, gray, 1.0]


def camera_axes(pos, target) -> np.ndarray:
    """MJCF xyaxes for a camera at `pos` looking at `target` with the world's z up."""
    forward = np.asarray(target, float) - np.asarray(pos, float)
    forward /= np.linalg.norm(forward)
    right = np.cross(forward, [0.0, 0.0, 1.0])
    right /= np.linalg.norm(right)
    up = np.cross(right, forward)
    return np.concatenate([right, up])


def check_scene(scene) -> None:
    """Raise ConfigError naming the first scene value that cannot describe the scene."""
    names = [j.name for j in scene.arm.joints]
    if len(set(names)) != len(names):
        raise ConfigError(f"scene.arm.joints has repeated names: {names}")
    for i, j in enumerate(scene.arm.joints):
        if j.body not in LINKS:
            raise ConfigError(f"scene.arm.joints[{i}].body is {j.body!r}; choose one of {list(LINKS)}")
        lo, hi = j.range
        if not lo < hi:
            raise ConfigError(f"scene.arm.joints[{i}].range must be [low, high] with low < high")
        if not j.moving and not lo <= j.fixed <= hi:
            raise ConfigError(f"scene.arm.joints[{i}].fixed={j.fixed} lies outside its range {list(j.range)}")
    if len(scene.arm.link_mass) != len(LINKS):
        raise ConfigError(f"scene.arm.link_mass needs one mass per link {list(LINKS)}, got {list(scene.arm.link_mass)}")
    for key, n in (("arm.shoulder", 3), ("camera.pos", 3), ("camera.target", 3), ("object.pos", 2),
                   ("desk.center", 2), ("desk.half_size", 2)):
        if len(OmegaConf.select(scene, key)) != n:
            raise ConfigError(f"scene.{key} needs {n} numbers, got {list(OmegaConf.select(scene, key))}")
    if scene.arm.shoulder[2] - scene.arm.hand_drop <= 0:
        raise ConfigError(f"scene.arm.hand_drop={scene.arm.hand_drop} puts the hand through the desk: it must be "
                          f"below the shoulder's height {scene.arm.shoulder[2]}")
    if not _on_desk(scene, np.array(scene.object.pos)[None]).all():
        raise ConfigError(f"scene.object.pos={list(scene.object.pos)} is off the desk {_desk_bounds(scene)}")


def _desk_bounds(scene) -> str:
    (x0, x1), (y0, y1) = [(c - h, c + h) for c, h in zip(scene.desk.center, scene.desk.half_size)]
    return f"(x in [{x0:.2f}, {x1:.2f}], y in [{y0:.2f}, {y1:.2f}])"


def _on_desk(scene, xy: np.ndarray) -> np.ndarray:
    c, h = np.array(scene.desk.center), np.array(scene.desk.half_size)
    return np.all(np.abs(xy - c) <= h, axis=-1)


def _poses(babble) -> np.ndarray:
    """The poses a tool is checked at: the initial poses and a 3x3x3 grid over the random poses' box."""
    low, high = np.array(babble.pose_low, float), np.array(babble.pose_high, float)
    grid = np.stack(np.meshgrid(*[np.linspace(a, b, 3) for a, b in zip(low, high)], indexing="ij"), -1)
    return np.vstack([np.array(babble.initial_poses, float), grid.reshape(-1, len(low))])


def check_tool_fits(scene, tool, babble, key: str = "tool") -> None:
    """A tool must lie above the desk, below the object's top, over the desk and clear of
    the torso at every pose babbling can reach (checked on a grid of poses)."""
    as_text = lambda c: OmegaConf.to_yaml(OmegaConf.to_container(c, resolve=True))  # noqa: E731
    _check_tool_fits(as_text(scene), as_text(tool), as_text(babble), key)


@functools.lru_cache(maxsize=256)
def _check_tool_fits(scene_text: str, tool_text: str, babble_text: str, key: str) -> None:
    scene, tool, babble = (OmegaConf.create(t) for t in (scene_text, tool_text, babble_text))
    name = f"tool '{tool.name}'" + (f" (named in {key})" if key != "tool" else "")
    bottom, top = tool.height - tool.thickness / 2, tool.height + tool.thickness / 2
    if bottom <= 0:
        raise ConfigError(f"{name} reaches {-bottom:.3f} m into the desk: tool.height must exceed "
                          f"tool.thickness / 2 = {tool.thickness / 2:.3f}")
    if bottom >= scene.object.height:
        raise ConfigError(f"{name} passes over the object (its bottom at {bottom:.3f} m, the object's top at "
                          f"{scene.object.height:.3f} m): lower tool.height")
    if top >= scene.arm.shoulder[2]:
        raise ConfigError(f"{name} rises to the arm's plane ({top:.3f} m >= {scene.arm.shoulder[2]:.3f} m): "
                          f"lower tool.height or tool.thickness")
    if not len(tool.segments):
        return
    corners = _tool_corners(scene, tool, _poses(babble))  # (P, S, 4, 2)
    off = ~_on_desk(scene, corners)
    if off.any():
        p, s, c = np.argwhere(off)[0]
        raise ConfigError(f"{name} is too long for the desk: at pose {_poses(babble)[p].round(2).tolist()} "
                          f"segment {s} reaches {corners[p, s, c].round(2).tolist()}, off the desk "
                          f"{_desk_bounds(scene)}; shorten tool.segments or enlarge scene.desk.half_size")
    boxes = segment_boxes(tool)
    for s, b in enumerate(boxes):
        back = b.center[0] - abs(b.half_length * math.cos(b.yaw)) - abs(b.half_width * math.sin(b.yaw))
        if back < -scene.arm.hand_length / 2:
            raise ConfigError(f"{name} passes through the arm: segment {s} reaches {-back:.3f} m behind the grip, "
                              f"past the wrist; tools point away from the hand")
    sx, sy, _ = scene.arm.shoulder
    rest = corners[: len(babble.initial_poses)]  # the initial poses, where the robot holds the tool at rest
    in_torso = (rest[..., 0] < sx - 0.02) & (np.abs(rest[..., 1]) < abs(sy) - 0.03)
    if in_torso.any():
        p, s, _ = np.argwhere(in_torso)[0]
        raise ConfigError(f"{name} passes through the body at initial pose {list(babble.initial_poses[p])}: "
                          f"segment {s} enters the torso; shorten or turn that segment")


def _tool_corners(scene, tool, poses: np.ndarray) -> np.ndarray:
    """World (x, y) of the four corners of every tool segment at each pose: (P, S, 4, 2)."""
    import mujoco

    model = mujoco.MjModel.from_xml_string(compile_scene(scene, tool))
    data = mujoco.MjData(model)
    moving = [int(model.joint(j.name).qposadr[0]) for j in scene.arm.joints if j.moving]
    held = [(int(model.joint(j.name).qposadr[0]), j.fixed) for j in scene.arm.joints if not j.moving]
    geoms = [model.geom(f"tool_{i}").id for i in range(len(tool.segments))]
    signs = np.array([[1, 1], [1, -1], [-1, 1], [-1, -1]], float)
    out = np.empty((len(poses), len(geoms), 4, 2))
    for p, pose in enumerate(poses):
        data.qpos[moving] = pose
        for adr, value in held:
            data.qpos[adr] = value
        mujoco.mj_kinematics(model, data)
        for s, g in enumerate(geoms):
            R = data.geom_xmat[g].reshape(3, 3)
            local = signs * model.geom_size[g, :2]  # (4, 2) corners in the box frame
            out[p, s] = data.geom_xpos[g, :2] + local @ R[:2, :2].T
    return out


def build_scene(scene, tool) -> mjcf.RootElement:
    """The MJCF model of `scene` (SceneConfig) with `tool` (ToolConfig) in the hand."""
    validate_tool(tool)
    check_scene(scene)
    arm, cam, obj, desk = scene.arm, scene.camera, scene.object, scene.desk
    root = mjcf.RootElement(model=f"tba_{tool.name}")
    root.compiler.angle = "radian"
    root.option.timestep = scene.physics.timestep
    root.option.integrator = scene.physics.integrator
    root.option.cone = scene.physics.cone
    root.visual.quality.offsamples = 0  # no multisampling: we area-average ourselves
    # coarse tessellation: invisible at 32x24, and it halves the software renderer's time
    root.visual.quality.numslices = 12
    root.visual.quality.numstacks = 6
    root.visual.map.znear = 0.01
    root.visual.headlight.ambient = [0.35, 0.35, 0.35]
    root.visual.headlight.diffuse = [0.45, 0.45, 0.45]
    root.visual.headlight.specular = [0.0, 0.0, 0.0]
    # the offscreen buffer must hold the supersampled frame
    root.visual.__getattr__("global").offwidth = max(640, cam.width * cam.supersample)
    root.visual.__getattr__("global").offheight = max(480, cam.height * cam.supersample)
    root.default.geom.friction = [obj.friction, 0.005, 0.0001]
    root.default.joint.damping = arm.damping
    root.default.joint.armature = arm.armature

    wb = root.worldbody
    wb.add("light", name="sun", pos=[0.3, 0.0, 2.0], dir=[0, 0, -1], directional=True,
           castshadow=False, diffuse=[0.5, 0.5, 0.5], specular=[0, 0, 0])
    # a colliding floor under a roomy desk: a pushed object must land somewhere
    wb.add("geom", name="floor", type="plane", size=[3, 3, 0.1], pos=[0, 0, desk.floor_z],
           rgba=_rgba(0.1), **SCENERY)
    wb.add("geom", name="desk", type="box",
           size=[desk.half_size[0], desk.half_size[1], desk.thickness / 2],
           pos=[desk.center[0], desk.center[1], -desk.thickness / 2], rgba=_rgba(desk.gray), **SCENERY)

    # torso (down through the desk's back edge, standing in for the legs) and head
    sx, sy, sz = arm.shoulder
    torso_top = sz + 0.12
    torso_bottom = desk.floor_z
    torso = wb.add("body", name="torso", pos=[sx - 0.12, 0.0, 0.5 * (torso_top + torso_bottom)])
    torso.add("geom", name="torso", type="box", size=[0.1, abs(sy) - 0.03, 0.5 * (torso_top - torso_bottom)],
              rgba=_rgba(0.4), **GHOST)
    head_pos = np.array(cam.pos) - [0.07, 0.0, 0.0]
    head = wb.add("body", name="head", pos=head_pos.tolist())
    head.add("geom", name="head", type="sphere", size=[0.09], rgba=_rgba(0.4), **GHOST)
    head.add("camera", name="head", pos=[0.07, 0.0, 0.0], fovy=cam.fovy,
             xyaxes=camera_axes(cam.pos, cam.target).tolist())

    # right arm: each link's frame starts at its proximal joint with x along the link
    lengths = [arm.upper_arm_length, arm.forearm_length, arm.hand_length]
    parent, pos = wb, [sx, sy, sz]
    links = {}
    for link, length, mass in zip(LINKS, lengths, arm.link_mass):
        body = parent.add("body", name=link, pos=pos, gravcomp=1)
        for j in (j for j in arm.joints if j.body == link):
            body.add("joint", name=j.name, type="hinge", axis=list(j.axis), range=list(j.range),
                     limited=True)
        if link == "hand":
            # the hand hangs from the wrist down to just above the desk
            top, bottom = arm.forearm_radius, -arm.hand_drop
            body.add("geom", name="hand", type="box", mass=mass, rgba=_rgba(arm.hand_gray),
                     size=[length / 2, arm.hand_width / 2, (top - bottom) / 2], pos=[length / 2, 0, (top + bottom) / 2],
                     **EFFECTOR)
        else:
            radius = arm.upper_arm_radius if link == "upper_arm" else arm.forearm_radius
            body.add("geom", name=link, type="capsule", mass=mass, rgba=_rgba(arm.gray),
                     fromto=[0, 0, 0, length, 0, 0], size=[radius], **GHOST)
        links[link] = body
        parent, pos = body, [length, 0.0, 0.0]

    _add_tool(links["hand"], tool, grip=[arm.hand_length / 2, 0.0, -sz])

    body = wb.add("body", name="object", pos=[obj.pos[0], obj.pos[1], obj.height / 2])
    body.add("freejoint", name="object")
    body.add("geom", name="object", type="cylinder", size=[obj.radius, obj.height / 2], mass=obj.mass,
             condim=4, rgba=_rgba(obj.gray), **OBJECT)

    for j in arm.joints:
        if j.moving:
            root.actuator.add("position", name=j.name, joint=j.name, kp=j.kp, kv=j.kv,
                              ctrlrange=list(j.range), ctrllimited=True)
        else:
            root.equality.add("joint", name=f"hold_{j.name}", joint1=j.name, polycoef=[j.fixed, 0, 0, 0, 0])
    return root


def _add_tool(hand, tool, grip) -> None:
    """Tool segments in the hand frame: origin at the grip point, at desk height."""
    boxes = segment_boxes(tool)
    volumes = [4 * b.half_length * b.half_width for b in boxes]
    for i, (b, vol) in enumerate(zip(boxes, volumes)):
        hand.add("geom", name=f"tool_{i}", type="box",
                 size=[b.half_length, b.half_width, tool.thickness / 2],
                 pos=[grip[0] + b.center[0], grip[1] + b.center[1], grip[2] + tool.height],
                 euler=[0.0, 0.0, b.yaw], mass=tool.mass * vol / sum(volumes), rgba=_rgba(tool.gray),
                 **EFFECTOR)


def compile_scene(scene, tool) -> str:
    """MJCF text of the scene: what worker processes compile with mujoco directly."""
    return build_scene(scene, tool).to_xml_string()
