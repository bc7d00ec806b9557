"""The forward-model ladder (docs/method.md, "The forward-model ladder"): how far each model
places the object at the end of a motion it is given, on held-out babbling of another seed,
per tool, in pixels beside "the object stays where it started".

Rungs, from the trivial answer up to the pipeline's body:

  stays     the object ends where it started
  nearest   the mean displacement of the k training motions nearest in joint trajectory
  reference a standard recurrent network over the joints and the object's start
            (tba/model/reference.py; a baseline, not the paper's model)
  position  the paper's MTRNN trained by the body's own code (mtrnn.*) with the object's
            recorded position as its image (two IO units in [0.1, 0.9]): no images
  readout   the true final frame's features read by the pixel readout: what the features allow
  body      the pipeline's body on the features at the tool's PB, as link (b) runs it

Every rung but the last two reads no image; those (IMAGE_FREE, tba/evaluation/rungs.py) are
computed once per babbling and shared by every body (the rungs stage), the last two per body
(the ladder stage). Scores, on the motions whose object the camera shows at their start and
end as a goal's must be (`in_view`): on those that moved it (at least ladder.moved_px) the
median final error and its ratio to "stays"; on those that never moved it (at most
ladder.still_px at any step) the median final error, how far a model places an object that
stays put.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import torch

from tba.evaluation.rungs import IMAGE_FREE_RUNGS
from tba.features import extractor as fx
from tba.features import readout
from tba.model import recognition, teacher
from tba.model.mtrnn import MTRNN, forward_model
from tba.sim import visibility

# every rung, in the ladder's order, with what predicts the object's final position (a report's words)
WHAT = {"stays": "it stays where it started (trivial)", "nearest": "the nearest training motions (baseline)",
        "reference": "a reference recurrent network over the joints (baseline, not the paper's)",
        "position": "the paper's MTRNN on the recorded position, no images",
        "readout": "the true final frame's features, read", "body": "the body on the features at the tool's PB"}
RUNGS = tuple(WHAT)
IMAGE_FREE = tuple(IMAGE_FREE_RUNGS)  # the rungs stage's (tba/evaluation/rungs.py)
WITH_IMAGES = ("readout", "body")  # body_rungs', the ladder stage's


def read_final(ex: fx.Extractor, reader, held: dict) -> np.ndarray:
    """(H, 2) px: the pixel readout of each held-out motion's true final frame's features."""
    return readout.predict(reader, fx.extract(ex, held["images"][:, -1]))


def body_rungs(model: MTRNN, ex: fx.Extractor, reader, pb: np.ndarray, held: dict, epochs: int,
               lr: float) -> dict[str, np.ndarray]:
    """{readout, body}: (H, 2) px each, for the held-out motions of one tool: the true final
    frame's features read, and the body's forward model at the tool's PB (pb,) (Cs(0)
    recognised from the joints, features closed loop), as link (b) runs it on goals."""
    x = teacher.make(ex, held, np.arange(len(held["joints"])))  # (H, T, io)
    pbs = torch.from_numpy(np.repeat(np.asarray(pb, np.float32)[None], len(x), 0))
    r = recognition.from_motion(model, x, epochs, lr, pb=pbs, label="ladder: Cs(0) of the motions")
    with torch.no_grad():
        final = model(x, r.cs0, pbs, forward_model(model.sizes))[:, -1, : model.sizes.features].numpy()
    return {"readout": read_final(ex, reader, held), "body": readout.predict(reader, final)}


def in_view(cfg, arrays: dict) -> np.ndarray:
    """(H,) bool: the held-out motions (babbled with cfg) whose object starts and ends inside
    the frame by eval.visible_margin_px and ends at least eval.min_seen_fraction seen, as a
    goal's must (tba/sim/visibility.py, the goal sets' own rule with no movement asked): where
    the image hides the object, no rung that reads images can place it, so every rung is scored
    on the same motions without them."""
    why = visibility.reasons(cfg, arrays, min_px=0.0)
    return ~(why["start_outside"] | why["end_outside"] | why["end_hidden"])


def table(predictions: dict, held: dict, view: dict, moved_px: float, still_px: float) -> pd.DataFrame:
    """One row per (tool, rung, held-out motion in view): its final error (px), how far the
    object really moved, and whether it counts as moved or still. predictions: tool -> rung ->
    (H, 2); view: tool -> (H,) bool, the motions scored (in_view)."""
    rows = []
    for tool, by_rung in predictions.items():
        px = held[tool]["object_px"]  # (H, T, 2)
        shift = np.linalg.norm(px[:, -1] - px[:, 0], axis=-1)
        most = np.linalg.norm(px - px[:, :1], axis=-1).max(1)  # farthest it ever was from its start
        keep = np.asarray(view[tool], bool)
        for rung, pred in by_rung.items():
            rows.append(pd.DataFrame({"tool": tool, "rung": rung, "motion": np.arange(len(px)),
                                      "error_px": np.linalg.norm(pred - px[:, -1], axis=-1),
                                      "displacement_px": shift, "moved": shift >= moved_px,
                                      "still": most <= still_px})[keep])
    return pd.concat(rows, ignore_index=True)


def metrics(t: pd.DataFrame) -> dict[str, float]:
    """ladder.<rung>.{moved_px, moved_x_stays, still_px}.<tool|all> (medians; x stays: the
    ratio to "stays" on the same moved motions), ladder.<rung>.worst_x_stays (the worst tool's
    ratio), ladder.motions.{moved, still}.<tool|all> (how many each median is over)."""
    out = {}
    groups = [*t.groupby("tool", sort=False), ("all", t)]
    for tool, g in groups:
        first = g[g.rung == g.rung.iloc[0]]
        out[f"ladder.motions.moved.{tool}"] = float(first.moved.sum())
        out[f"ladder.motions.still.{tool}"] = float(first.still.sum())
        stays_px = g[(g.rung == "stays") & g.moved].error_px.median()
        for rung, r in g.groupby("rung", sort=False):
            moved = r[r.moved].error_px.median()
            out[f"ladder.{rung}.moved_px.{tool}"] = float(moved)
            out[f"ladder.{rung}.moved_x_stays.{tool}"] = float(moved / stays_px)
            out[f"ladder.{rung}.still_px.{tool}"] = float(r[r.still].error_px.median())
    for rung in dict.fromkeys(t.rung):
        out[f"ladder.{rung}.worst_x_stays"] = max(out[f"ladder.{rung}.moved_x_stays.{tool}"]
                                                  for tool in dict.fromkeys(t.tool))
    return out


def summary(t: pd.DataFrame) -> pd.DataFrame:
    """The ladder as a table a reader reads: one row per rung, moved px (x stays) and still px
    per tool and over all tools."""
    m = metrics(t)
    tools = [*dict.fromkeys(t.tool), "all"]
    rows = []
    for rung in dict.fromkeys(t.rung):
        row = {"rung": rung}
        for tool in tools:
            row[f"{tool} moved"] = f"{m[f'ladder.{rung}.moved_px.{tool}']:.2f} ({m[f'ladder.{rung}.moved_x_stays.{tool}']:.2f}x)"
            row[f"{tool} still"] = f"{m[f'ladder.{rung}.still_px.{tool}']:.2f}"
        rows.append(row)
    return pd.DataFrame(rows)


# what an evaluate run carries of each rung (eval.ladder.<rung>.<score>), and the report reads
LADDER_SCORES = ("moved_px.all", "moved_x_stays.all", "still_px.all", "worst_x_stays")


def headline(m: dict) -> dict[str, float]:
    """The ladder's numbers an evaluate run carries beside the chain (eval.ladder.*): every
    rung's moved px, ratio to stays and still px over all tools, and its worst tool's ratio."""
    keep = [f"ladder.{r}.{k}" for r in RUNGS for k in LADDER_SCORES]
    return {f"eval.{k}": m[k] for k in keep + ["ladder.motions.moved.all", "ladder.motions.still.all"] if k in m}
