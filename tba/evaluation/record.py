"""A Rerun recording of an evaluation's example goals (tba/recording.py)."""

from __future__ import annotations

from pathlib import Path

from tba import recording
from tba.features import extractor as fx
from tba.sim.show import scene_poser


def record(path: Path, cfg, gen, outcomes: dict, run_id: str) -> Path:
    """Example goals: goal image, the planned prediction against the executed frames, planned
    against executed joints, and the arm, tool and object in 3-D over time."""
    import rerun as rr

    from tba import figures

    a, ex = gen.arrays, gen.tools.body.features.extractor
    F = ex.n_features
    names = [j.name for j in cfg.scene.arm.joints if j.moving]
    predicted = {r: fx.decode(ex, a["plan.prediction"][r, :, :F]) for r in outcomes["kept"]}  # (T - 1, H, W) each
    rec = recording.open_recording(path, run_id, "evaluate")
    try:
        frame = 0
        for t in cfg.eval.tools:
            model, data, pose = scene_poser(gen.goal_cfgs[t])
            recording.log_geoms(rec, model, data, root=f"{t}/scene", static=True)
            for r in (r for r in sorted(outcomes["kept"]) if a["tool"][r] == t):
                out = outcomes["kept"][r]
                T = out["images"].shape[0]
                for k in range(T):
                    rec.set_time("frame", sequence=frame)
                    frame += 1
                    if k == 0:
                        rec.log("log", rr.TextLog(f"tool {t} goal {a['goal'][r]} (episode {a['episode'][r]})"))
                    rec.log(f"{t}/goal", rr.Image(a["goal_image"][r]))
                    rec.log(f"{t}/executed", rr.Image(out["images"][k]))
                    if k > 0:
                        rec.log(f"{t}/predicted", rr.Image(figures.to_uint8(predicted[r][k - 1])))
                    for j, name in enumerate(names):
                        rec.log(f"{t}/joints/{name}/planned", rr.Scalars(float(a["plan.samples"][r, k, j])))
                        rec.log(f"{t}/joints/{name}/executed", rr.Scalars(float(out["joints"][k, j])))
                    pose(out["joints"][k], out["object_pos"][k], out["object_quat"][k])
                    recording.log_geoms(rec, model, data, root=f"{t}/scene")
                    rec.log(f"{t}/scene/goal_object", rr.Points3D([a["goal_pos"][r]], radii=0.01))
    finally:
        recording.close_recording(rec)
    return path
