"""The hot loop: run one babbling sequence on the raw MuJoCo model and render its frames.

dm_control builds the model (tba.sim.scene); this module compiles its XML with mujoco
and steps `mujoco.mj_step` and `mujoco.Renderer` directly, which were several times
faster here than dm_control's Physics wrappers on the same model.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass
from typing import Optional

import numpy as np

import tba  # noqa: F401  (sets MUJOCO_GL before mujoco loads)
import mujoco

from tba.config import ConfigError
from tba.sim.trajectory import reference

GRAY = np.array([0.299, 0.587, 0.114], np.float32)  # ITU-R 601 luma


@dataclass
class Sim:
    model: mujoco.MjModel
    data: mujoco.MjData
    renderer: mujoco.Renderer
    camera: int
    width: int
    height: int
    supersample: int
    moving_qpos: np.ndarray  # qpos addresses of the moving joints, in config order
    fixed_qpos: np.ndarray  # qpos addresses of the held joints
    fixed_value: np.ndarray
    object_qpos: int  # address of the object's free joint (x y z qw qx qy qz)
    object_geom: int
    part_bit: list[int]  # per geom: 1 for the hand, 2 << i for tool segment i, 0 otherwise


def make_sim(xml: str, scene) -> Sim:
    model = mujoco.MjModel.from_xml_string(xml)
    data = mujoco.MjData(model)
    cam = scene.camera
    try:
        renderer = mujoco.Renderer(model, height=cam.height * cam.supersample, width=cam.width * cam.supersample)
    except mujoco.FatalError as err:
        raise RuntimeError(
            f"MuJoCo could not open an offscreen GL context ({err}). MuJoCo fixes its GL backend "
            "when first imported: import tba before mujoco or dm_control, or export MUJOCO_GL=egl"
        ) from err
    renderer.scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = 0
    renderer.scene.flags[mujoco.mjtRndFlag.mjRND_SKYBOX] = 0
    joints = scene.arm.joints
    addr = lambda name: int(model.joint(name).qposadr[0])  # noqa: E731
    names = [model.geom(i).name for i in range(model.ngeom)]
    return Sim(
        model=model, data=data, renderer=renderer,
        camera=int(model.camera("head").id), width=cam.width, height=cam.height, supersample=cam.supersample,
        moving_qpos=np.array([addr(j.name) for j in joints if j.moving], int),
        fixed_qpos=np.array([addr(j.name) for j in joints if not j.moving], int),
        fixed_value=np.array([j.fixed for j in joints if not j.moving], float),
        object_qpos=addr("object"),
        object_geom=int(model.geom("object").id),
        part_bit=[part_bit(n) for n in names],
    )


def part_bit(geom_name: str) -> int:
    """The contact bit of a geom: bit 0 the hand, bit i + 1 tool segment i (tool_i)."""
    if geom_name == "hand":
        return 1
    if geom_name.startswith("tool_"):
        return 2 << int(geom_name[len("tool_"):])
    return 0


def sim_key(xml: str) -> str:
    return hashlib.sha256(xml.encode()).hexdigest()


def render_gray(sim: Sim) -> np.ndarray:
    """(height, width) uint8: the head camera's frame, rendered supersampled, area-averaged."""
    sim.renderer.update_scene(sim.data, camera=sim.camera)
    rgb = sim.renderer.render()  # (H*s, W*s, 3) uint8
    s = sim.supersample
    gray = rgb.astype(np.float32) @ GRAY  # (H*s, W*s)
    small = gray.reshape(sim.height, s, sim.width, s).mean(axis=(1, 3))  # (H, W) area average
    return np.clip(np.rint(small), 0, 255).astype(np.uint8)


def touching_parts(sim: Sim) -> int:
    """Bit mask of the hand and tool segments in contact now (see part_bit). Hand and tool
    collide with the object alone (scene.EFFECTOR's bits), so any contact of theirs is a
    touch of the object."""
    n = sim.data.ncon
    if n == 0:
        return 0
    # called every control update: plain ints over the few pairs cost a tenth of a numpy reduce
    bits, parts = sim.part_bit, 0
    for a, b in sim.data.contact.geom[:n].tolist():
        parts |= bits[a] | bits[b]
    return parts


def project(sim: Sim, points: np.ndarray) -> np.ndarray:
    """World points (..., 3) -> pixel coordinates (..., 2) as (u, v) in the small image.

    u runs right and v down from the image's top-left corner, pixel i covering [i, i+1).
    Pinhole model of MuJoCo's camera, which looks along its frame's -z with y up:
    p_c = R^T (p - c);  u = W/2 + f x_c / -z_c;  v = H/2 - f y_c / -z_c;  f = (H/2) / tan(fovy/2).
    """
    c = sim.data.cam_xpos[sim.camera]
    R = sim.data.cam_xmat[sim.camera].reshape(3, 3)
    pc = (np.asarray(points, float) - c) @ R  # (..., 3) in camera frame
    f = 0.5 * sim.height / np.tan(np.deg2rad(sim.model.cam_fovy[sim.camera]) / 2)
    depth = -pc[..., 2]
    u = 0.5 * sim.width + f * pc[..., 0] / depth
    v = 0.5 * sim.height - f * pc[..., 1] / depth
    return np.stack([u, v], axis=-1)


def timing(babble, scene) -> tuple[int, int]:
    """(physics steps per control update, control updates per sample), checked to divide."""
    dt = scene.physics.timestep
    steps = babble.control_period_s / dt
    controls = babble.sample_period_s / babble.control_period_s
    if abs(steps - round(steps)) > 1e-6 or round(steps) < 1:
        raise ConfigError(f"babble.control_period_s={babble.control_period_s} must be a whole number of "
                          f"scene.physics.timestep={dt}")
    if abs(controls - round(controls)) > 1e-6 or round(controls) < 1:
        raise ConfigError(f"babble.sample_period_s={babble.sample_period_s} must be a whole number of "
                          f"babble.control_period_s={babble.control_period_s}")
    return int(round(steps)), int(round(controls))


SETTLE_S = 0.2  # the object settles on the desk before the first sample


def waypoint_setpoints(points: np.ndarray, babble, scene) -> np.ndarray:
    """Servo set-points (controls * (T - 1), J) along babbling's quintic legs through `points`:
    the set-point at the end of each control update."""
    _, controls = timing(babble, scene)
    T = babble.samples
    t_ctrl = (np.arange((T - 1) * controls) + 1) * babble.control_period_s
    return reference(points, t_ctrl, (T - 1) * babble.sample_period_s)


def sample_setpoints(samples: np.ndarray, babble, scene) -> np.ndarray:
    """Servo set-points (controls * (T - 1), J) through T joint samples (T, J) taken every
    babble.sample_period_s, e.g. a planned motion: a shape-preserving cubic (PCHIP), which
    never overshoots between samples, so a set-point stays inside the joints' range whenever
    the samples do."""
    from scipy.interpolate import PchipInterpolator

    _, controls = timing(babble, scene)
    T = babble.samples
    if samples.ndim != 2 or samples.shape[0] != T:
        raise ValueError(f"joint samples of shape {list(samples.shape)}; expected [{T}, joints]")
    t_samples = np.arange(T) * babble.sample_period_s
    t_ctrl = (np.arange((T - 1) * controls) + 1) * babble.control_period_s
    return PchipInterpolator(t_samples, samples, axis=0)(t_ctrl)


def run_sequence(sim: Sim, points: np.ndarray, babble, scene, object_xy=None) -> dict[str, np.ndarray]:
    """Babbling: drive the arm through `points` (poses of the moving joints) along quintic legs."""
    return run_setpoints(sim, points[0], waypoint_setpoints(points, babble, scene), babble, scene, object_xy)


def run_setpoints(sim: Sim, initial: np.ndarray, setpoints: np.ndarray, babble, scene,
                  object_xy=None, render: str = "all", until: Optional[int] = None) -> dict[str, np.ndarray]:
    """The one stepping loop: from `initial` at rest, follow `setpoints` (controls * (T - 1), J),
    one per control update, and sample every babble.sample_period_s.

    The object starts at `object_xy` (default: scene.object.pos). Returns per-sample arrays
    over T = babble.samples samples: the first is the initial pose at rest after the object
    settled; `contact_parts` is the bit mask of what touched the object since the previous sample.
    The camera renders every sample (render="all": `images`), the last one only ("last":
    `final_image`, about a quarter of an episode's time saved) or none; the physics is the same.
    With `until`, the episode stops at that sample (arrays of until + 1 samples): what a longer
    run shows up to there, at a fraction of its time (re-planning looks at a prefix).
    """
    m, d = sim.model, sim.data
    steps, controls = timing(babble, scene)
    T = babble.samples
    if setpoints.shape != ((T - 1) * controls, len(sim.moving_qpos)):
        raise ValueError(f"set-points of shape {list(setpoints.shape)}; {T} samples need "
                         f"[{(T - 1) * controls}, {len(sim.moving_qpos)}] (one per control update)")
    mujoco.mj_resetData(m, d)
    d.qpos[sim.moving_qpos] = initial
    d.qpos[sim.fixed_qpos] = sim.fixed_value
    if object_xy is not None:
        d.qpos[sim.object_qpos:sim.object_qpos + 2] = object_xy
    d.ctrl[:] = initial
    mujoco.mj_step(m, d, nstep=int(round(SETTLE_S / m.opt.timestep)))
    mujoco.mj_forward(m, d)

    if until is not None and not 0 <= until < T:
        raise ValueError(f"until={until}: an episode of {T} samples stops at a sample 0 .. {T - 1}")
    J = len(sim.moving_qpos)
    T = T if until is None else until + 1
    out = {
        "joints": np.empty((T, J), np.float32),
        "targets": np.empty((T, J), np.float32),
        "object_pos": np.empty((T, 3), np.float32),
        "object_quat": np.empty((T, 4), np.float32),
        "contact_parts": np.zeros(T, np.uint16),
    }
    if render == "all":
        out["images"] = np.empty((T, sim.height, sim.width), np.uint8)
    for k in range(T):
        if k > 0:
            parts = 0
            for c in range((k - 1) * controls, k * controls):
                d.ctrl[:] = setpoints[c]
                mujoco.mj_step(m, d, nstep=steps)
                parts |= touching_parts(sim)
            out["contact_parts"][k] = parts
        out["joints"][k] = d.qpos[sim.moving_qpos]
        out["targets"][k] = setpoints[k * controls - 1] if k > 0 else initial
        out["object_pos"][k] = d.qpos[sim.object_qpos:sim.object_qpos + 3]
        out["object_quat"][k] = d.qpos[sim.object_qpos + 3:sim.object_qpos + 7]
        mujoco.mj_kinematics(m, d)  # mj_step leaves geom poses one step behind qpos
        if render == "all":
            out["images"][k] = render_gray(sim)
        elif render == "last" and k == T - 1:
            out["final_image"] = render_gray(sim)
    out["contact"] = out["contact_parts"] > 0
    out["object_px"] = project(sim, out["object_pos"]).astype(np.float32)  # (T, 2)
    return out


def cm_per_px(sim: Sim, point: np.ndarray) -> float:
    """Desk centimetres per image pixel at a desk point (mean over the x and y directions)."""
    p = np.asarray(point, float)
    d = 0.05
    du = np.linalg.norm(project(sim, p + [d, 0, 0]) - project(sim, p - [d, 0, 0]))
    dv = np.linalg.norm(project(sim, p + [0, d, 0]) - project(sim, p - [0, d, 0]))
    return float(100 * 2 * d / np.mean([du, dv]))
