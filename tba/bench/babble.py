"""Babbling benchmark: frames per second, and the ratio against dm_control's default path.

    python -m tba.bench.babble            # or: make bench

Prints, from one run on this machine:
1. single-process frames/s of tba's hot loop (raw mujoco.mj_step + mujoco.Renderer with
   shadows off, supersampled) and of dm_control's plain default path on the same scene and
   trajectories (Physics.step(nstep) per set-point, Physics.render at 32x24 with the MJCF default
   lighting: shadows on, multisampling), and their ratio;
2. single-process episodes/s of executing a motion when the camera renders every sample, the
   last one only (an evaluated motion) or none (the oracle's candidates), and of its physics
   alone stepped in C by mujoco.rollout (what a loop outside Python could gain at most);
3. wall time of paper-scale babbling (75 sequences per initial pose) for the trained tools
   (bare, I, T) and for all seven, using every core, and whether the parallel result is
   bit-identical to a single-process run.
Nothing is cached or logged: it times the simulation itself, not MLflow or disk.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

import tba  # noqa: F401
from tba.schema import register_configs
from tba.sim import babble, physics
from tba.sim.pool import make_pool, worker_count
from tba.sim.scene import build_scene, compile_scene
from tba.sim.trajectory import reference

TRAINED = ["bare", "I", "T"]
ALL = ["bare", "I", "T", "L", "J", "Y", "C"]


def compose(tool: str, overrides: list[str] = ()):
    from hydra import compose as hydra_compose, initialize_config_dir

    from tba.cli import CONF_DIR

    register_configs()
    with initialize_config_dir(config_dir=CONF_DIR, version_base="1.3"):
        return hydra_compose("config", overrides=[f"tool={tool}", "scale=paper", *overrides])


def dm_control_default_fps(cfg, points: np.ndarray, starts: np.ndarray) -> float:
    """The same sequences through dm_control's Physics with its default rendering."""
    from dm_control import mjcf

    model = build_scene(cfg.scene, cfg.tool)
    model.find("light", "sun").castshadow = True  # the MJCF default
    model.visual.quality.offsamples = 4  # the MJCF default
    model.visual.quality.numslices = 28
    model.visual.quality.numstacks = 16
    phys = mjcf.Physics.from_mjcf_model(model)
    b = cfg.babble
    steps, controls = physics.timing(b, cfg.scene)
    duration = (b.samples - 1) * b.sample_period_s
    t_ctrl = (np.arange((b.samples - 1) * controls) + 1) * b.control_period_s
    moving = [j.name for j in cfg.scene.arm.joints if j.moving]
    start = time.perf_counter()
    for pts, xy in zip(points, starts):
        ref = reference(pts, t_ctrl, duration)
        with phys.reset_context():
            phys.named.data.qpos[moving] = pts[0]
            phys.named.data.qpos["object"][:2] = xy
            phys.data.ctrl[:] = pts[0]
        for k in range(b.samples):
            if k > 0:
                for c in range((k - 1) * controls, k * controls):
                    phys.data.ctrl[:] = ref[c]
                    phys.step(nstep=steps)
            rgb = phys.render(height=cfg.scene.camera.height, width=cfg.scene.camera.width, camera_id="head")
            _ = rgb.astype(np.float32) @ physics.GRAY
    return len(points) * b.samples / (time.perf_counter() - start)


def single_process_fps(cfg, points: np.ndarray, starts: np.ndarray) -> float:
    sim = physics.make_sim(compile_scene(cfg.scene, cfg.tool), cfg.scene)
    physics.run_sequence(sim, points[0], cfg.babble, cfg.scene, starts[0])  # warm-up
    start = time.perf_counter()
    for pts, xy in zip(points, starts):
        physics.run_sequence(sim, pts, cfg.babble, cfg.scene, xy)
    return len(points) * cfg.babble.samples / (time.perf_counter() - start)


def episodes_per_s(cfg, points: np.ndarray, starts: np.ndarray) -> dict[str, float]:
    """Single-process episodes/s of executing motions, by what the camera renders: every
    sample (babbling, kept episodes), the last (an evaluated motion) or none (the oracle's
    candidates), each timed on the same motions, interleaved so drift hits all alike."""
    sim = physics.make_sim(compile_scene(cfg.scene, cfg.tool), cfg.scene)
    setpoints = [physics.waypoint_setpoints(p, cfg.babble, cfg.scene) for p in points]
    seconds = {"all": 0.0, "last": 0.0, "none": 0.0}
    for sp, pts, xy in zip(setpoints, points, starts):
        for render in seconds:
            start = time.perf_counter()
            physics.run_setpoints(sim, pts[0], sp, cfg.babble, cfg.scene, xy, render)
            seconds[render] += time.perf_counter() - start
    seconds["rollout"] = rollout_seconds(sim, setpoints, points, starts, cfg)
    return {k: len(points) / v for k, v in seconds.items()}


def rollout_seconds(sim, setpoints: list, points: np.ndarray, starts: np.ndarray, cfg) -> float:
    """The same episodes' physics alone, stepped in C by mujoco.rollout (settling included, no
    contact check, sampling or frame): the most that moving the loop out of Python could gain."""
    import mujoco
    from mujoco import rollout

    m, d = sim.model, sim.data
    steps, _ = physics.timing(cfg.babble, cfg.scene)
    spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
    state = np.empty(mujoco.mj_stateSize(m, spec))
    total = 0.0
    for sp, pts, xy in zip(setpoints, points, starts):
        start = time.perf_counter()
        mujoco.mj_resetData(m, d)
        d.qpos[sim.moving_qpos], d.qpos[sim.fixed_qpos] = pts[0], sim.fixed_value
        d.qpos[sim.object_qpos:sim.object_qpos + 2] = xy
        d.ctrl[:] = pts[0]
        mujoco.mj_step(m, d, nstep=int(round(physics.SETTLE_S / m.opt.timestep)))
        mujoco.mj_getState(m, d, state, spec)
        rollout.rollout(m, d, state[None], np.repeat(sp, steps, axis=0)[None])  # ctrl per physics step
        total += time.perf_counter() - start
    return total


def babble_tools(tools: list[str], workers: int) -> tuple[float, dict]:
    """Wall time (pool start-up included) and data of babbling every tool at paper scale."""
    start = time.perf_counter()
    pool = make_pool(workers) if workers > 1 else None
    try:
        data = {t: babble.simulate(compose(t, [f"babble.workers={workers}"]), pool=pool) for t in tools}
    finally:
        if pool is not None:
            pool.shutdown()
    return time.perf_counter() - start, data


def identical(a: dict, b: dict) -> bool:
    return all(np.array_equal(a[t][k], b[t][k]) for t in a for k in a[t] if k != "seconds")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--sequences", type=int, default=10, help="sequences for the single-process comparison")
    ap.add_argument("--skip-identity", action="store_true", help="skip the single-process identity check")
    args = ap.parse_args()

    cfg = compose("T")
    points, _, starts = babble.plan(cfg)
    idx = np.linspace(0, len(points) - 1, args.sequences).round().astype(int)
    ours = single_process_fps(cfg, points[idx], starts[idx])
    few = idx[: max(2, args.sequences // 5)]
    dmc = dm_control_default_fps(cfg, points[few], starts[few])
    print(f"single process, tool T, {cfg.babble.samples} samples x {cfg.babble.sample_period_s} s:")
    print(f"  tba hot loop (mj_step + Renderer)      {ours:8.0f} frames/s")
    print(f"  dm_control Physics.step + .render      {dmc:8.0f} frames/s")
    print(f"  ratio                                   {ours / dmc:8.1f} x")
    eps = episodes_per_s(cfg, points[idx], starts[idx])
    print(f"executing a motion, single process: {eps['all']:.1f} episodes/s rendering every sample, "
          f"{eps['last']:.1f} the last ({eps['last'] / eps['all']:.2f} x), {eps['none']:.1f} none "
          f"({eps['none'] / eps['all']:.2f} x)")
    print(f"  its physics alone in C (mujoco.rollout, no contact check or sampling): {eps['rollout']:.1f} "
          f"episodes/s, {eps['rollout'] / eps['none']:.2f} x rendering none")

    workers = worker_count(cfg.babble)
    for tools, target in ((TRAINED, 20.0), (ALL, 45.0)):
        seconds, data = babble_tools(tools, workers)
        frames = sum(d["images"].shape[0] * d["images"].shape[1] for d in data.values())
        line = (f"paper scale, {len(tools)} tools ({','.join(tools)}): {frames} frames in {seconds:.1f} s "
                f"on {workers} workers = {frames / seconds:.0f} frames/s (target <= {target:.0f} s)")
        print(line, flush=True)
        if tools is TRAINED and not args.skip_identity:
            seconds1, data1 = babble_tools(tools, 1)
            print(f"  single process: {seconds1:.1f} s; parallel result bit-identical: {identical(data, data1)}")


if __name__ == "__main__":
    main()
