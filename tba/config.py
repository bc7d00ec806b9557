"""Structured configs: the schema every YAML file in conf/ is merged into.

Hydra validates each composed config against these dataclasses, so a misspelt key in a
YAML file or on the command line is an error naming that key, not a silently ignored
value. Defaults here are only the schema's; the numbers a user sees live in conf/*.yaml.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Optional

from hydra.core.config_store import ConfigStore
from omegaconf import MISSING, DictConfig, OmegaConf


CONF_DIR = str(Path(__file__).resolve().parent.parent / "conf")


class ConfigError(ValueError):
    """A config value that composes but makes no sense (e.g. a negative length)."""


# --------------------------------------------------------------------------- tools
@dataclass
class Segment:
    """One box of a tool, in the hand frame (metres; x out of the hand, y to its left)."""

    length: float = MISSING  # runs this far from (x, y) in direction `angle`
    width: float = MISSING
    x: float = 0.0
    y: float = 0.0
    angle: float = 0.0  # degrees, counter-clockwise from the hand's x axis


@dataclass
class ToolConfig:
    name: str = MISSING
    segments: list[Segment] = field(default_factory=list)
    thickness: float = 0.03  # vertical extent of every segment (m)
    height: float = 0.04  # segment centre above the desk (m): below the object's top
    mass: float = 0.1  # whole tool (kg), spread over segments by volume
    gray: float = 0.8  # rendered brightness, 0..1 (the camera is grayscale)


# --------------------------------------------------------------------------- scene
@dataclass
class JointConfig:
    name: str = MISSING
    body: str = MISSING  # which arm link the joint moves: upper_arm, forearm or hand
    axis: list[float] = MISSING  # in that link's frame
    range: list[float] = MISSING  # radians, human range of motion
    moving: bool = False  # moving joints are driven by babbling; the rest held at `fixed`
    fixed: float = 0.0
    kp: float = 400.0  # position servo gain (moving joints only)
    kv: float = 20.0


@dataclass
class ArmConfig:
    shoulder: list[float] = MISSING  # world position of the shoulder (m)
    upper_arm_length: float = 0.28
    forearm_length: float = 0.24
    hand_length: float = 0.08
    hand_drop: float = 0.10  # the hand hangs this far below the arm plane to reach the object
    upper_arm_radius: float = 0.035
    forearm_radius: float = 0.03
    link_mass: list[float] = field(default_factory=lambda: [2.0, 1.2, 0.4])
    damping: float = 0.5
    armature: float = 0.02
    joints: list[JointConfig] = field(default_factory=list)


@dataclass
class CameraConfig:
    pos: list[float] = MISSING
    target: list[float] = MISSING  # the point the optical axis passes through
    fovy: float = 75.0
    width: int = 32
    height: int = 24
    supersample: int = 4  # render this many times larger, then area-average down


@dataclass
class ObjectConfig:
    pos: list[float] = MISSING  # (x, y) on the desk
    radius: float = 0.04
    height: float = 0.08
    mass: float = 0.15
    friction: float = 0.5
    gray: float = 0.55


@dataclass
class DeskConfig:
    center: list[float] = MISSING  # (x, y); the desk's top is at z = 0
    half_size: list[float] = MISSING  # (x, y)
    thickness: float = 0.04
    floor_z: float = -0.75
    gray: float = 0.25


@dataclass
class PhysicsConfig:
    timestep: float = 0.002
    integrator: str = "implicitfast"
    cone: str = "elliptic"


@dataclass
class SceneConfig:
    arm: ArmConfig = field(default_factory=ArmConfig)
    camera: CameraConfig = field(default_factory=CameraConfig)
    object: ObjectConfig = field(default_factory=ObjectConfig)
    desk: DeskConfig = field(default_factory=DeskConfig)
    physics: PhysicsConfig = field(default_factory=PhysicsConfig)


# --------------------------------------------------------------------------- babbling
@dataclass
class BabbleConfig:
    sequences_per_pose: int = 75
    initial_poses: list[list[float]] = MISSING  # one row of moving-joint angles per pose
    pose_low: list[float] = MISSING  # random poses 2, 3, ... drawn uniformly in [low, high]
    pose_high: list[float] = MISSING
    random_poses: int = 2  # initial -> pose 2 -> pose 3: two quintic legs
    samples: int = 30
    sample_period_s: float = 0.2
    control_period_s: float = 0.01  # servo set-point update rate
    workers: int = 0  # processes; 0 = one per core
    chunk: int = 5  # sequences per work item
    select: str = "all"  # all | contact: which sequences later stages learn from (Fig 13 vs 14)


# --------------------------------------------------------------------------- features
@dataclass
class HFConfig:
    damping: float = 1.0  # initial Levenberg-Marquardt lambda
    max_cg: int = 250
    cg_eps: float = 5e-4  # Martens' relative-progress tolerance
    warm_decay: float = 0.95
    precond_exponent: float = 0.75
    backtrack: float = 1.3
    weight_decay: float = 2e-5
    grad_batch: int = 0  # images for the gradient; 0 = the whole training set
    curv_batch: int = 1000  # images for the Gauss-Newton products
    precond_cases: int = 256  # images for the preconditioner's squared gradients; 0 = none


@dataclass
class AdamConfig:
    lr: float = 1e-3
    batch: int = 128
    weight_decay: float = 0.0


@dataclass
class SOMConfig:
    rows: int = 5
    cols: int = 5
    sigma_start: float = 0.0  # 0: half the map's larger side
    sigma_end: float = 0.5


@dataclass
class FeaturesConfig:
    kind: str = "dnn"  # dnn | som
    tools: list[str] = field(default_factory=lambda: ["bare", "I", "T"])  # trained on
    eval_tools: list[str] = field(default_factory=lambda: ["L", "J", "Y", "C"])  # evaluated only
    hidden: list[int] = field(default_factory=lambda: [1000, 500, 250])
    n_features: int = 25
    optimizer: str = "hf"  # hf | adam (DNN only)
    init: str = "sparse"  # sparse (Martens 2010) | xavier
    iterations: int = 50  # HF iterations, Adam epochs or SOM batch iterations
    time_budget_s: float = 0.0  # stop training after this many seconds; 0 = no limit
    eval_every: int = 1
    heldout_fraction: float = 0.1  # of each trained tool's sequences, never trained on
    seed: int = 0
    hf: HFConfig = field(default_factory=HFConfig)
    adam: AdamConfig = field(default_factory=AdamConfig)
    som: SOMConfig = field(default_factory=SOMConfig)
    record_sequences: int = 2  # per tool, in the .rrd


# --------------------------------------------------------------------------- MTRNN
@dataclass
class MTRNNConfig:
    # IO is the feature count plus the moving joints (25 + 3 = 28), derived, not set
    fast: int = 60
    slow: int = 10
    pb: int = 5
    tau_io: float = 2.0
    tau_fast: float = 5.0
    tau_slow: float = 70.0
    feedback: float = 0.5  # training feedback rate a, 0 < a < 1
    lr: float = 1e-3  # body weights and Cs(0)
    pb_lr: float = 1e-2  # PB values and weights, and recognition
    body_epochs: int = 3000
    pb_epochs: int = 2000
    recognition_epochs: int = 1000
    heldout_fraction: float = 0.1
    tools_cs0: str = "body"  # body: a tool sequence keeps the Cs(0) of the same motion's bare-hand sequence; learn
    pb_tools: list[str] = field(default_factory=lambda: ["bare", "I", "T"])
    recognize_tools: list[str] = field(default_factory=lambda: ["L", "J", "Y", "C"])
    seed: int = 0
    record_sequences: int = 2


# --------------------------------------------------------------------------- tracking
@dataclass
class TrackingConfig:
    uri: str = "sqlite:///mlflow.db"
    experiment: str = "tba"
    artifact_location: Optional[str] = None  # None: MLflow's default for a new experiment
    contact_sheet_sequences: int = 8  # rows of the PNG contact sheet
    record_sequences: int = 4  # sequences shown in full (images, joints, 3-D) in the .rrd


@dataclass
class PathsConfig:
    cache: str = "cache"
    runs: str = "runs"  # per-run files (recordings, figures) before they go to MLflow


@dataclass
class Config:
    stage: str = "babble"
    seed: int = 0
    tool: ToolConfig = field(default_factory=ToolConfig)
    scene: SceneConfig = field(default_factory=SceneConfig)
    babble: BabbleConfig = field(default_factory=BabbleConfig)
    features: FeaturesConfig = field(default_factory=FeaturesConfig)
    mtrnn: MTRNNConfig = field(default_factory=MTRNNConfig)
    tracking: TrackingConfig = field(default_factory=TrackingConfig)
    paths: PathsConfig = field(default_factory=PathsConfig)


def register_configs() -> None:
    ConfigStore.instance().store(name="tba_schema", node=Config)


def to_container(cfg: DictConfig) -> dict:
    return OmegaConf.to_container(cfg, resolve=True, throw_on_missing=True)


def flatten(d: dict, prefix: str = "") -> dict[str, str]:
    """{'a': {'b': 1}, 'c': [1, 2]} -> {'a.b': '1', 'c': '[1, 2]'}: MLflow params."""
    out: dict[str, str] = {}
    for k, v in d.items():
        key = f"{prefix}{k}"
        if isinstance(v, dict):
            out.update(flatten(v, key + "."))
        else:
            out[key] = str(v)
    return out
