"""Do the tools differ where the paper's claims need them to? Measured on babbling data.

The same seed moves the arm identically with every tool (and starts the object at the same
place), so two tools' data sets pair up sequence by sequence. Per pair of tools:
- `outcome_differs`: the share of identical motions whose final object position differs by
  more than 1 px: what the tool's shape changes in the world;
- `image_msd`: the mean squared difference of their images (pixels in [0, 1]): how much of
  the tool the camera sees.
Before training anything on a data set, these say whether it can carry a tool signal.
"""

from __future__ import annotations

import itertools

import numpy as np


def paired(a: dict, b: dict) -> bool:
    """Whether two data sets hold the same motions from the same object starts."""
    return (a["waypoints"].shape == b["waypoints"].shape and np.array_equal(a["waypoints"], b["waypoints"])
            and np.array_equal(a["object_pos"][:, 0, :2], b["object_pos"][:, 0, :2]))


def outcome_differs(a: dict, b: dict, px: float = 1.0) -> float:
    """Share of paired sequences whose final object pixel differs by more than `px`."""
    return float((np.linalg.norm(a["object_px"][:, -1] - b["object_px"][:, -1], axis=-1) > px).mean())


def image_msd(a: dict, b: dict) -> float:
    return float((((a["images"] / 255.0) - (b["images"] / 255.0)) ** 2).mean())


def tool_signal(data: dict[str, dict], px: float = 1.0) -> dict[str, float]:
    """Metrics `data.outcome_differs.X.Y` and `data.image_msd.X.Y` for every pair of paired
    data sets in `data` (tool -> arrays), in the order given."""
    m = {}
    for x, y in itertools.combinations(data, 2):
        if paired(data[x], data[y]):
            m[f"data.outcome_differs.{x}.{y}"] = outcome_differs(data[x], data[y], px)
            m[f"data.image_msd.{x}.{y}"] = image_msd(data[x], data[y])
    return m


def table(metrics: dict[str, float], tools: list[str]) -> str:
    """The outcome-difference shares as a markdown matrix (upper triangle)."""
    lines = ["| outcome differs > 1 px | " + " | ".join(tools) + " |", "|---" * (len(tools) + 1) + "|"]
    for i, x in enumerate(tools):
        cells = []
        for j, y in enumerate(tools):
            v = metrics.get(f"data.outcome_differs.{x}.{y}", metrics.get(f"data.outcome_differs.{y}.{x}"))
            cells.append(f"{100 * v:.0f} %" if v is not None and j > i else "")
        lines.append(f"| {x} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"
