"""Tools as data: a list of boxes in the hand frame (conf/tool/NAME.yaml).

A segment starts at (x, y) and runs `length` metres in direction `angle` (degrees,
counter-clockwise from the hand's x axis), `width` metres wide. This module finds and
loads tool files and turns a tool's segments into box centres, half-sizes and yaws.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

from omegaconf import OmegaConf

from tba.config import CONF_DIR, ConfigError, ToolConfig


@dataclass(frozen=True)
class Box:
    center: tuple[float, float]  # hand frame (m)
    half_length: float
    half_width: float
    yaw: float  # radians


def validate_tool(tool) -> None:
    """Raise ConfigError if the tool has no name (its numbers: tba.validate.check_tools)."""
    if not str(tool.name).strip():
        raise ConfigError("tool.name is empty: give the tool a name")


def segment_boxes(tool) -> list[Box]:
    boxes = []
    for seg in tool.segments:
        yaw = math.radians(seg.angle)
        # centre = start + (length / 2) * direction
        cx = seg.x + 0.5 * seg.length * math.cos(yaw)
        cy = seg.y + 0.5 * seg.length * math.sin(yaw)
        boxes.append(Box((cx, cy), 0.5 * seg.length, 0.5 * seg.width, yaw))
    return boxes


def tool_dirs() -> list[Path]:
    """conf/tool/ plus the tool/ folder of every config directory on Hydra's search path."""
    dirs = [Path(CONF_DIR) / "tool"]
    from hydra.core.hydra_config import HydraConfig

    if HydraConfig.initialized():
        for entry in HydraConfig.get().searchpath:
            if entry.startswith("file://"):
                dirs.append(Path(entry[len("file://"):]) / "tool")
    return dirs


def known_tools() -> list[str]:
    return sorted({p.stem for d in tool_dirs() for p in d.glob("*.yaml")})


def load_tool(name: str, key: str = "tool"):
    """The ToolConfig of tool `name` (as `tool=NAME` would compose it), checked."""
    for d in reversed(tool_dirs()):  # a user's folder wins over the shipped one
        path = d / f"{name}.yaml"
        if path.is_file():
            try:
                tool = OmegaConf.merge(OmegaConf.structured(ToolConfig), OmegaConf.load(path))
            except Exception as err:  # omegaconf's validation errors name the bad key
                raise ConfigError(f"{path}: {err}") from err
            validate_tool(tool)
            return tool
    raise ConfigError(f"{key} names unknown tool {name!r}; known tools: {', '.join(known_tools())} "
                      f"(add one as tool/{name}.yaml in a folder on hydra.searchpath)")
