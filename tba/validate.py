"""Check the whole config before any work: every value that can be wrong fails here,
with a message naming its key and what is allowed.

Two kinds of checks:
- ranges: every number in the config within the range its schema field declares
  (tba/config.py, `setting(default, range)`); a test makes sure every number has one.
- checks that relate several values (a SOM's size and the feature count, a tool that must
  fit the scene, stage names, the tracking store), below.
"""

from __future__ import annotations

import functools
import re
from typing import Iterator

from omegaconf import DictConfig, ListConfig, OmegaConf

from tba import stages
from tba.config import ConfigError, Kind, to_container
from tba.schema import range_of


def numeric_leaves(cfg: DictConfig, prefix: str = "") -> Iterator[tuple[str, object]]:
    """(dotted key, value) of every int or float in cfg, list items numbered."""
    items = enumerate(cfg) if isinstance(cfg, ListConfig) else cfg.items()
    for k, v in items:
        key = f"{prefix}{k}"
        if isinstance(v, (DictConfig, ListConfig)):
            yield from numeric_leaves(v, key + ".")
        elif isinstance(v, (int, float)) and not isinstance(v, bool):
            yield key, v


def display(key: str) -> str:
    """'tool.segments.1.width' -> 'tool.segments[1].width', as a user writes it in YAML terms."""
    return re.sub(r"\.(\d+)", r"[\1]", key)


def check_ranges(cfg: DictConfig, context: str = "") -> None:
    for key, value in numeric_leaves(cfg):
        rule = range_of(key)
        if rule is not None and not rule.admits(float(value)):
            raise ConfigError(f"{display(key)} must be {rule.describe()}, got {value}{context}")


def _tool_lists(cfg) -> list[tuple[str, list[str]]]:
    return [("features.tools", list(cfg.features.tools)), ("features.eval_tools", list(cfg.features.eval_tools)),
            ("mtrnn.pb_tools", list(cfg.mtrnn.pb_tools)), ("mtrnn.recognize_tools", list(cfg.mtrnn.recognize_tools)),
            ("eval.tools", list(cfg.eval.tools))]


def check_tool_fields(tool, source: str) -> None:
    """A tool's YAML gives its name and segments, and every segment its length and width."""
    for name in ("name", "segments"):
        if OmegaConf.is_missing(tool, name):
            hint = "segments: [] for a bare hand" if name == "segments" else "name: NAME"
            raise ConfigError(f"{source}: the tool has no `{name}`: add it to its YAML ({hint}; see conf/tool/T.yaml)")
    for i, seg in enumerate(tool.segments):
        for name in ("length", "width"):
            if OmegaConf.is_missing(seg, name):
                raise ConfigError(f"{source}: segments[{i}] has no `{name}`: give every segment a length and a "
                                  f"width in metres (see conf/tool/T.yaml)")


def check_tools(cfg) -> None:
    """Every tool the config names exists, is well formed and fits the scene."""
    from tba.sim.scene import check_tool_fits
    from tba.sim.tools import load_tool, validate_tool

    def check(tool, key: str) -> None:
        where = "" if key == "tool" else f" (tool '{tool.name}', named in {key})"
        check_tool_fields(tool, f"tool{where}")
        validate_tool(tool)
        check_ranges(OmegaConf.create({"tool": OmegaConf.to_container(tool)}), where)
        check_tool_fits(cfg.scene, tool, cfg.babble, key)

    check(cfg.tool, "tool")
    checked = {cfg.tool.name}
    for key, names in _tool_lists(cfg):
        if len(set(names)) != len(names):
            raise ConfigError(f"{key} names a tool twice: {names}")
        for name in names:
            if name not in checked:  # each tool once, named by the first list that has it
                check(load_tool(name, key), key)
                checked.add(name)


def check_features(cfg) -> None:
    f = cfg.features
    if not f.tools:
        raise ConfigError("features.tools is empty: name the tools whose images train the extractor")
    if "bare" not in f.tools:
        raise ConfigError("features.tools must include 'bare': the body model learns from bare-hand images")
    if f.adam.object_weight > 0 and f.kind == Kind.dnn and f.optimizer != "adam":
        raise ConfigError(f"features.adam.object_weight={f.adam.object_weight} weights the object's pixels in Adam's "
                          f"loss, but features.optimizer={getattr(f.optimizer, 'value', f.optimizer)}: use "
                          f"features.optimizer=adam or set the weight to 0")
    if f.kind == Kind.som and f.n_features != f.som.rows * f.som.cols:
        raise ConfigError(f"features.n_features={f.n_features} must equal features.som.rows * features.som.cols = "
                          f"{f.som.rows * f.som.cols} for a SOM (its features are the map's activations)")
    if f.kind == Kind.spatial and f.n_features != 2 * f.spatial.keypoints:
        raise ConfigError(f"features.n_features={f.n_features} must equal 2 * features.spatial.keypoints = "
                          f"{2 * f.spatial.keypoints} for the spatial autoencoder (its features are an (x, y) "
                          f"per keypoint)")
    if f.kind == Kind.spatial and not len(f.spatial.channels):
        raise ConfigError("features.spatial.channels=[] leaves the spatial autoencoder without convolutions: "
                          "give their widths, e.g. features.spatial.channels=[16,16]")
    if f.kind == Kind.dnn and not len(f.hidden):
        raise ConfigError("features.hidden=[] leaves the autoencoder without hidden layers (a linear map, not "
                          "the paper's deep network): give its encoder widths, e.g. features.hidden=[1000,500,250]")
    pixels = cfg.scene.camera.width * cfg.scene.camera.height
    if f.kind == Kind.dnn and f.n_features > pixels:
        raise ConfigError(f"features.n_features={f.n_features} exceeds the image's {pixels} pixels: "
                          f"an autoencoder's code must be narrower than its input")


def check_split(cfg) -> None:
    n = cfg.babble.sequences_per_pose * len(cfg.babble.initial_poses)
    held = max(1, int(round(cfg.split.heldout_fraction * n)))
    if held >= n:
        raise ConfigError(f"split.heldout_fraction={cfg.split.heldout_fraction} holds out all {n} sequences of a "
                          f"data set: lower it or babble more (babble.sequences_per_pose)")


def check_mtrnn(cfg) -> None:
    m = cfg.mtrnn
    if m.prefix_steps > cfg.babble.samples - 2:
        raise ConfigError(f"mtrnn.prefix_steps={m.prefix_steps} leaves nothing to predict in sequences of "
                          f"babble.samples={cfg.babble.samples}: it must be at most babble.samples - 2")
    if m.body_sequences is not None:
        poses = len(cfg.babble.initial_poses)
        if m.body_motions != "own":
            raise ConfigError(f"mtrnn.body_sequences={m.body_sequences} sets the body's own babbling, but "
                              f"mtrnn.body_motions={getattr(m.body_motions, 'value', m.body_motions)} learns from the tools' set: use "
                              f"mtrnn.body_motions=own or leave mtrnn.body_sequences null")
        if m.body_sequences % poses:
            raise ConfigError(f"mtrnn.body_sequences={m.body_sequences} does not divide among the {poses} initial "
                              f"poses (babble.initial_poses): use a multiple of {poses}")
    if m.residual and m.displacement:
        raise ConfigError("mtrnn.residual and mtrnn.displacement both set what a feature unit predicts: choose one")
    if m.cell != "mtrnn" and m.cs0_encoder:
        raise ConfigError(f"mtrnn.cs0_encoder encodes the slow context's start, and mtrnn.cell={getattr(m.cell, 'value', m.cell)} has no "
                          f"slow context: use mtrnn.cell=mtrnn or mtrnn.cs0_encoder=false")
    if m.zero_cs0 and m.cs0_encoder:
        raise ConfigError("mtrnn.zero_cs0 and mtrnn.cs0_encoder both set the slow context's start: choose one")
    if not m.pb_tools:
        raise ConfigError("mtrnn.pb_tools is empty: name the tools whose sequences train the PB weights")


def check_eval(cfg) -> None:
    e, joints = cfg.eval, sum(j.moving for j in cfg.scene.arm.joints)
    if e.goal_seed == cfg.seed:
        raise ConfigError(f"eval.goal_seed={e.goal_seed} equals seed={cfg.seed}, the training babbling's seed: "
                          f"goals must be episodes no stage trained on; choose another eval.goal_seed")
    if len(e.object_offset) != 2:
        raise ConfigError(f"eval.object_offset={list(e.object_offset)} must be [dx, dy] in metres")
    for i, pose in enumerate(e.initial_poses):
        if len(pose) != joints:
            raise ConfigError(f"eval.initial_poses[{i}]={list(pose)} must give {joints} angles, one per moving joint")
    if e.object_spread is not None and len(e.object_spread) != 2:
        raise ConfigError(f"eval.object_spread={list(e.object_spread)} must be [dx, dy] half-widths in metres (or null)")
    if not e.tools:
        raise ConfigError("eval.tools is empty: name the tools to evaluate")
    if not e.radii:
        raise ConfigError("eval.radii is empty: give the success radii in pixels")
    if plans(cfg.stage):  # resolving the methods imports them all (torch): seconds a babble run need not pay
        from tba.evaluation import methods

        names = [m.name for m in methods.selected(cfg)]  # every name known, plan among them, none twice
        for m in e.compare_also:
            if m == "plan" or m not in names:
                raise ConfigError(f"eval.compare_also names {m!r}: give methods of eval.methods={names} other than "
                                  f"plan (plan is compared with every method anyway)")
    if not cfg.plan.optimise or set(cfg.plan.optimise) - {"cs0", "pb"}:
        raise ConfigError(f"plan.optimise={list(cfg.plan.optimise)} must name cs0 and/or pb")
    if cfg.plan.loss_steps > cfg.babble.samples - 1:
        raise ConfigError(f"plan.loss_steps={cfg.plan.loss_steps} exceeds the babble.samples - 1 = "
                          f"{cfg.babble.samples - 1} predicted frames")


def plans(stage: str) -> bool:
    """Whether `stage` runs the planning methods: generate, or a stage built on its results."""
    return stage in stages.STAGES and "generate" in stages.closure(stage)


def check_stage(cfg) -> None:
    if cfg.stage not in stages.NAMED:
        raise ConfigError(f"stage={cfg.stage!r} is not a stage; choose one of {', '.join(stages.NAMED)}")


@functools.lru_cache(maxsize=64)
def _validate_text(text: str) -> None:
    from tba.sim import babble, physics
    from tba.sim.scene import check_scene
    from tba.tracking import check_store

    cfg = OmegaConf.create(text)
    check_ranges(cfg)
    check_scene(cfg.scene)
    babble.plan(cfg)
    physics.timing(cfg.babble, cfg.scene)
    check_split(cfg)
    check_features(cfg)
    check_mtrnn(cfg)
    check_eval(cfg)
    check_tools(cfg)
    check_store(cfg.tracking)


def validate(cfg: DictConfig) -> None:
    """Raise ConfigError naming the first bad key of `cfg`; do nothing else."""
    from omegaconf.errors import MissingMandatoryValue

    check_stage(cfg)
    check_tool_fields(cfg.tool, "tool")  # a user's tool file that lacks a field: named before anything reads it
    try:
        text = OmegaConf.to_yaml(to_container(cfg))
    except MissingMandatoryValue as err:
        raise ConfigError(f"{err.full_key} has no value (???): set it in its YAML or on the command line") from err
    _validate_text(text)
