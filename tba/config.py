"""The config schema: every setting's type, default, meaning, range and cache relevance, in
one place, save a planning method's own settings, which its module declares
(tba/evaluation/methods/; tba/schema.py merges them in and reads the whole).

Hydra merges the YAML files of conf/ into these dataclasses, so a misspelt key or a value
of the wrong type is an error naming the key. Each default is declared once: here, or (for
fields left MISSING here) in the group option file that describes one choice, such as the
scene (conf/scene/) or a tool (conf/tool/). Scale and experiment files only override, and a
plain `tba` run composes one: `scale=quick` (conf/config.yaml), which sets the data sizes and
training budgets of a quick trial over the defaults here (`scale=paper`: the paper's, `tiny`:
the tests'), so what a run uses is its composed config (`tba --cfg job`, or its MLflow params).
Beside each default, `setting(default, RANGE, key=STAGES | why=REASON)` declares the values a
number may take (tba/validate.py checks them before any work) and the stages whose cache keys
hash it, or why none does; each stage's key reads its settings from here (tba/schema.py `keyed`).

Seeds: the top-level `seed` drives every stage; `split.seed`, `features.seed` and
`mtrnn.seed` follow it unless set, so `seed=1,2,3` gives three independent replicates.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from enum import Enum
from pathlib import Path
from typing import Optional

from omegaconf import II, MISSING, DictConfig, OmegaConf

from tba.experiments import PAPER

CONF_DIR = str(Path(__file__).resolve().parent.parent / "conf")


class ConfigError(ValueError):
    """A config value that composes but makes no sense (e.g. a negative length)."""


# --------------------------------------------------------------------------- declaring a setting
@dataclass(frozen=True)
class Range:
    """The values a number may take (tba/validate.py refuses any other, naming the key)."""

    lo: float = -math.inf  # the least value allowed ...
    hi: float = math.inf  # ... and the greatest
    lo_open: bool = False  # lo itself is not allowed
    hi_open: bool = False  # hi itself is not allowed

    def admits(self, v: float) -> bool:
        if not math.isfinite(v):
            return False
        above = v > self.lo if self.lo_open else v >= self.lo
        below = v < self.hi if self.hi_open else v <= self.hi
        return above and below

    def describe(self) -> str:
        lo = "" if self.lo == -math.inf else f"{'>' if self.lo_open else '>='} {self.lo:g}"
        hi = "" if self.hi == math.inf else f"{'<' if self.hi_open else '<='} {self.hi:g}"
        return " and ".join(p for p in (lo, hi) if p) or "finite"


ANY = Range()
POSITIVE = Range(0.0, lo_open=True)
NON_NEGATIVE = Range(0.0)
AT_LEAST_1 = Range(1)
UNIT = Range(0.0, 1.0)  # a brightness or a share
FRACTION = Range(0.0, 1.0, lo_open=True, hi_open=True)


def setting(default=MISSING, range: Optional[Range] = None, *, factory=None, key: str = "",
            why: Optional[str] = None):
    """A schema field with what is known of it beside its default: `range`, the values a number
    (or each number of a list) may take; `key`, the cache keys it enters (space-separated:
    a stage, or `extractor[.KIND[.OPTIMIZER]]` for the feature extractor of that kind), or
    `why` it enters none. A field without either takes its enclosing field's (a whole `scene`
    enters babble's key); tests/test_config.py fails on a setting that has neither."""
    meta = {"range": range, "key": tuple(key.split()), "why": why}
    if factory is not None:
        return field(default_factory=factory, metadata=meta)
    return field(default=default, metadata=meta)


class Select(str, Enum):
    """Which babbling sequences the MTRNN learns from (the paper's Fig. 13 vs Fig. 14)."""

    all = "all"
    contact = "contact"


class Kind(str, Enum):
    dnn = "dnn"  # the sand-glass autoencoder
    som = "som"  # the self-organising map baseline
    spatial = "spatial"  # a convolutional autoencoder whose code is keypoints (beyond the paper)


class Optimizer(str, Enum):
    hf = "hf"  # Hessian-free (Martens 2010), the paper's method
    adam = "adam"  # the comparison optimiser


class Init(str, Enum):
    sparse = "sparse"  # Martens (2010): 15 nonzero incoming weights per unit
    xavier = "xavier"  # Glorot-uniform


class BodyCell(str, Enum):
    """The body model's recurrent cell (tba/model/cells.py)."""

    mtrnn = "mtrnn"  # the paper's multiple-timescale RNN: leaky logistic units, fast and slow context
    lstm = "lstm"  # a gated cell with PB inputs (beyond the paper; the Ogata lab's current models)
    gru = "gru"  # ... its GRU variant


class ToolsCs0(str, Enum):
    shared = "shared"  # one Cs(0) per motion, shared by every tool's sequence of that motion, fitted next to PB
    body = "body"  # a tool sequence keeps the Cs(0) the body model recognises on the same motion's bare-hand sequence
    learn = "learn"  # each sequence's own Cs(0), fitted next to its PB


class ToolsPb(str, Enum):
    sequence = "sequence"  # the paper: each training sequence its own PB, self-organising (or not) by tool
    tool = "tool"  # one PB per trained tool, its sequences share it: PB can carry the tool and nothing else


class PlanSpace(str, Enum):
    """What the goal-image planner searches."""

    motion = "motion"  # the motion itself: CEM over babbling's via-poses, outcomes from the forward model
    cs0 = "cs0"  # the paper's: BPTT on Cs(0) and PB through the closed loop, the motion generated from them


class ToolsBody(str, Enum):
    frozen = "frozen"  # the paper: W and b stay as the body learnt them; PB alone bends the model
    tuned = "tuned"  # W and b are fine-tuned on the tools' sequences with PB (beyond the paper: what frozen costs)


class BodyMotions(str, Enum):
    own = "own"  # its own bare-hand babbling (babble.motions=body), disjoint from the tools' motions
    shared = "shared"  # the tools' bare-hand data set


class Motions(str, Enum):
    """Which set of random babbling motions a data set draws (the same set for every tool)."""

    tools = "tools"  # the tools' data sets (the features, PB and goals come from these)
    body = "body"  # the body model's own bare-hand babbling: motions PB is never fitted on


# --------------------------------------------------------------------------- tools
@dataclass
class Segment:
    """One box of a tool, in the hand frame (metres; x out of the hand, y to its left)."""

    length: float = setting(MISSING, POSITIVE)  # runs this far from (x, y) in direction `angle`
    width: float = setting(MISSING, POSITIVE)  # across the direction of travel
    x: float = setting(0.0, ANY)  # start point, out of the hand
    y: float = setting(0.0, ANY)  # start point, to the hand's left
    angle: float = setting(0.0, ANY)  # degrees, counter-clockwise from the hand's x axis


@dataclass
class ToolConfig:
    name: str = MISSING  # what runs, tags and figures call it
    segments: list[Segment] = MISSING  # boxes; the bare hand has none
    thickness: float = setting(0.03, POSITIVE)  # vertical extent of every segment (m)
    height: float = setting(0.04, POSITIVE)  # segment centre above the desk (m): below the object's top
    mass: float = setting(0.1, POSITIVE)  # whole tool (kg), spread over segments by volume
    # rendered brightness, 0..1: one level for every tool, black against the mid-gray desk
    # (0.4), the bright arm (0.8) and the white object, so that tools differ by shape alone
    gray: float = setting(0.0, UNIT)


# --------------------------------------------------------------------------- scene
@dataclass
class JointConfig:
    name: str = MISSING  # the MuJoCo joint's name
    body: str = MISSING  # the arm link the joint moves: upper_arm, forearm or hand
    axis: list[float] = setting(MISSING, ANY)  # in that link's frame
    # [low, high] radians: a human range of motion (assumed)
    range: list[float] = setting(MISSING, Range(-math.pi, math.pi))
    moving: bool = False  # moving joints are driven by babbling; the rest are held at `fixed`
    fixed: float = setting(0.0, ANY)  # the angle a held joint keeps (rad)
    kp: float = setting(400.0, POSITIVE)  # position-servo stiffness (moving joints only)
    kv: float = setting(20.0, NON_NEGATIVE)  # position-servo damping


@dataclass
class ArmConfig:
    shoulder: list[float] = setting(MISSING, ANY)  # world position of the shoulder (m)
    upper_arm_length: float = setting(MISSING, POSITIVE)  # (m); the scene file gives adult-human sizes
    forearm_length: float = setting(MISSING, POSITIVE)  # (m)
    hand_length: float = setting(MISSING, POSITIVE)  # (m)
    hand_width: float = setting(MISSING, POSITIVE)  # across the palm (m): the hand is a box hanging from the wrist
    # the hand hangs this far below the arm plane to reach the object (m)
    hand_drop: float = setting(MISSING, POSITIVE)
    upper_arm_radius: float = setting(MISSING, POSITIVE)  # capsule radii (m), seen by the camera only
    forearm_radius: float = setting(MISSING, POSITIVE)  # (m)
    link_mass: list[float] = setting(MISSING, POSITIVE)  # upper arm, forearm, hand (kg)
    gray: float = setting(MISSING, UNIT)  # the links' rendered brightness, 0..1
    hand_gray: float = setting(MISSING, UNIT)  # the hand's
    damping: float = setting(MISSING, NON_NEGATIVE)  # joint damping (N m s / rad)
    armature: float = setting(MISSING, NON_NEGATIVE)  # joint armature (kg m^2)
    joints: list[JointConfig] = MISSING  # all seven, from the shoulder out


@dataclass
class CameraConfig:
    pos: list[float] = setting(MISSING, ANY)  # world position (m)
    target: list[float] = setting(MISSING, ANY)  # the point the optical axis passes through
    fovy: float = setting(MISSING, Range(1.0, 170.0))  # vertical field of view (degrees)
    width: int = setting(MISSING, Range(4, 1024))  # pixels of the image the models see
    height: int = setting(MISSING, Range(4, 1024))  # (paper: 32 x 24)
    supersample: int = setting(MISSING, Range(1, 16))  # render this many times larger, then area-average down


@dataclass
class ObjectConfig:
    pos: list[float] = setting(MISSING, ANY)  # (x, y) on the desk (m)
    radius: float = setting(MISSING, POSITIVE)  # the cylinder's (m)
    height: float = setting(MISSING, POSITIVE)  # (m)
    mass: float = setting(MISSING, POSITIVE)  # (kg)
    friction: float = setting(MISSING, POSITIVE)  # sliding friction with desk, hand and tool
    gray: float = setting(MISSING, UNIT)  # rendered brightness, 0..1


@dataclass
class DeskConfig:
    center: list[float] = setting(MISSING, ANY)  # (x, y); the desk's top is at z = 0
    half_size: list[float] = setting(MISSING, POSITIVE)  # (x, y) (m)
    thickness: float = setting(MISSING, POSITIVE)  # (m)
    # a floor under the desk catches pushed-off objects
    floor_z: float = setting(MISSING, Range(hi=0.0, hi_open=True))
    gray: float = setting(MISSING, UNIT)  # rendered brightness, 0..1


@dataclass
class PhysicsConfig:
    timestep: float = setting(MISSING, Range(1e-05, 0.05))  # (s)
    integrator: str = MISSING  # a MuJoCo integrator name
    cone: str = MISSING  # MuJoCo friction cone: pyramidal or elliptic


@dataclass
class SceneConfig:
    """The humanoid at its desk; values in conf/scene/NAME.yaml."""

    arm: ArmConfig = field(default_factory=ArmConfig)
    camera: CameraConfig = field(default_factory=CameraConfig)
    object: ObjectConfig = field(default_factory=ObjectConfig)
    desk: DeskConfig = field(default_factory=DeskConfig)
    physics: PhysicsConfig = field(default_factory=PhysicsConfig)


# --------------------------------------------------------------------------- babbling
@dataclass
class BabbleConfig:
    sequences_per_pose: int = setting(75, AT_LEAST_1, key="babble")  # paper: 75 per initial pose, per tool
    # one row of moving-joint angles (shoulder_yaw, elbow, wrist_yaw; rad) per initial pose:
    # the paper starts left and right of the object
    initial_poses: list[list[float]] = setting(range=ANY, factory=lambda: [[0.0, 1.35, 0.0], [-1.0, 0.9, 0.0]],
                                               key="babble")
    # random poses drawn in [low, high]
    pose_low: list[float] = setting(range=ANY, factory=lambda: [-1.2, 0.4, -1.0], key="babble")
    pose_high: list[float] = setting(range=ANY, factory=lambda: [0.2, 1.9, 1.0], key="babble")  # (rad, assumed)
    # paper: initial -> pose 2 -> pose 3, two quintic legs
    random_poses: int = setting(2, AT_LEAST_1, key="babble")
    # each sequence's object starts uniformly in scene.object.pos +- this (m; assumed): the
    # trained region, so that tool parts other than the shaft engage the object
    object_spread: list[float] = setting(range=NON_NEGATIVE, factory=lambda: [0.08, 0.14], key="babble")
    samples: int = setting(30, Range(2), key="babble")  # paper: 30 samples ...
    sample_period_s: float = setting(0.2, POSITIVE, key="babble")  # ... every 0.2 s (6 s)
    control_period_s: float = setting(0.01, POSITIVE, key="babble")  # servo set-point update period (assumed)
    # set by the stages: the body stage babbles its own motions
    motions: Motions = setting(Motions.tools, key="babble")
    workers: int = setting(0, NON_NEGATIVE, why="speed only")  # processes; 0 = one per core
    chunk: int = setting(5, AT_LEAST_1, why="speed only")  # sequences per work item
    # the sequences the MTRNN learns from: all | contact (Fig. 13 vs 14)
    select: Select = setting(Select.all, key="tools")
    # contact: a tool's distinctive part touched the object, or hand or tool moved it this far (px; assumed)
    select_min_px: float = setting(4.0, NON_NEGATIVE, key="body tools")


@dataclass
class SplitConfig:
    """The one train / held-out split of every babbling data set, shared by all stages."""

    heldout_fraction: float = setting(0.1, FRACTION)  # of each data set's sequences, never trained on by any stage
    seed: int = setting(II("seed"), NON_NEGATIVE)  # which sequences; follows the top-level seed unless set


# --------------------------------------------------------------------------- features
@dataclass
class HFConfig:
    iterations: int = setting(50, AT_LEAST_1)  # HF iterations: the training budget
    damping: float = setting(10.0, POSITIVE)  # initial Levenberg-Marquardt lambda (assumed; Martens 2010 used 45)
    max_cg: int = setting(30, AT_LEAST_1)  # CG iterations per HF step at most (assumed; Martens 2010: 250)
    cg_eps: float = setting(5e-4, POSITIVE)  # Martens' relative-progress tolerance
    warm_decay: float = setting(0.95, UNIT)  # CG starts at this times the previous solution
    precond_exponent: float = setting(0.75, UNIT)  # M = (diag + lambda) ** exponent
    # CG iterates saved at ceil(backtrack ** j) for backtracking
    backtrack: float = setting(1.3, Range(1.0, lo_open=True))
    weight_decay: float = setting(2e-5, NON_NEGATIVE)  # L2 cost on all parameters (Martens 2010)
    boost: float = setting(1.5, Range(1.0, lo_open=True))  # lambda *= boost when rho < 1/4
    drop: float = setting(0.6666666666666666, FRACTION)  # lambda *= drop when rho > 3/4
    # sufficient-decrease constant of the line search (Martens & Sutskever 2012)
    armijo: float = setting(1e-2, FRACTION)
    line_search_steps: int = setting(20, NON_NEGATIVE)  # shrinks tried before a step is rejected
    line_search_shrink: float = setting(0.8, FRACTION)  # step scale per shrink
    grad_batch: int = setting(1000, NON_NEGATIVE)  # images for the gradient (assumed); 0 = the whole training set
    # images for the Gauss-Newton products, drawn from the gradient's (assumed)
    curv_batch: int = setting(100, AT_LEAST_1)
    # images for the preconditioner's squared gradients; 0 = no preconditioner
    precond_cases: int = setting(256, NON_NEGATIVE)


@dataclass
class AdamConfig:
    epochs: int = setting(50, AT_LEAST_1)  # the training budget
    lr: float = setting(1e-3, POSITIVE)  # learning rate
    batch: int = setting(128, AT_LEAST_1)  # images per mini-batch
    weight_decay: float = setting(0.0, NON_NEGATIVE)  # L2 penalty (torch.optim.Adam's)
    # the object's pixels weighted this many times more in the reconstruction loss (beyond the
    # paper; 0: every pixel alike). The object is the only white thing in the scene, so a pixel
    # counts as the object's where its target brightness exceeds autoencoder.OBJECT_LEVEL; the
    # 25 features then keep where the object is, which a few pixels of 768 otherwise do not buy
    object_weight: float = setting(0.0, NON_NEGATIVE)


@dataclass
class SOMConfig:
    rows: int = setting(5, AT_LEAST_1)  # a 5x5 map gives 25 features, the DNN's width
    cols: int = setting(5, AT_LEAST_1)  # features.n_features must be rows * cols
    iterations: int = setting(30, AT_LEAST_1)  # batch-SOM iterations
    # neighbourhood width at the start (map units); 0 = half the larger side
    sigma_start: float = setting(0.0, NON_NEGATIVE)
    sigma_end: float = setting(0.5, POSITIVE)  # ... and at the end: the width shrinks geometrically


@dataclass
class SpatialConfig:
    keypoints: int = setting(12, AT_LEAST_1)  # K: features.n_features must be 2K, an (x, y) per keypoint (assumed)
    channels: list[int] = setting(range=AT_LEAST_1, factory=lambda: [16, 16])  # encoder convolutions (assumed)
    # the decoder's blob radius, pixels (assumed: the object is 3 px wide)
    sigma_px: float = setting(1.3, POSITIVE)
    # Adam epochs (paper scale: held-out error below the DNN's in ~2 min on 2 cores)
    epochs: int = setting(12, AT_LEAST_1)
    lr: float = setting(2e-3, POSITIVE)  # Adam's learning rate (assumed)
    batch: int = setting(128, AT_LEAST_1)  # images per mini-batch (assumed)
    # the object's pixels count 1 + w times in the loss, as features.adam.object_weight does the
    # DNN's (beyond the paper): unweighted, whether a keypoint settles on the 3-pixel object
    # depends on the training seed (docs/method.md, "Features")
    object_weight: float = setting(100.0, NON_NEGATIVE)


@dataclass
class FeaturesConfig:
    # set by the group option: features=dnn | features=som | features=spatial
    kind: Kind = setting(MISSING, key="extractor")
    # images the extractor trains on
    tools: list[str] = setting(factory=lambda: ["bare", "I", "T"], key="extractor")
    # evaluated only (unseen)
    eval_tools: list[str] = setting(factory=lambda: ["L", "J", "Y", "C"],
                                    why="enters the features evaluation's key as those tools' babbling keys")
    # set by the group option: 25 (paper) for dnn and som, 2K for spatial
    n_features: int = setting(MISSING, AT_LEAST_1, key="extractor")
    # DNN encoder widths (assumed)
    hidden: list[int] = setting(range=AT_LEAST_1, factory=lambda: [1000, 500, 250], key="extractor.dnn")
    # DNN: a linear code layer, as in Martens (2010) (false: logistic)
    linear_code: bool = setting(True, key="extractor.dnn")
    # DNN only. Adam by default (docs/benchmarks.md, "Why the defaults"); hf is the paper's
    # method, one override away
    optimizer: Optimizer = setting(Optimizer.adam, key="extractor.dnn")
    init: Init = setting(Init.sparse, key="extractor.dnn")  # DNN only
    # also stop after this many seconds (machine-dependent); 0 = no limit
    time_budget_s: float = setting(0.0, NON_NEGATIVE, key="extractor.dnn extractor.spatial")
    # held-out error every this many iterations (learning curve)
    eval_every: int = setting(1, AT_LEAST_1, key="extractor.dnn extractor.spatial")
    # initial weights and mini-batches; follows the top-level seed unless set
    seed: int = setting(II("seed"), NON_NEGATIVE, key="extractor")
    hf: HFConfig = setting(factory=HFConfig, key="extractor.dnn.hf")
    adam: AdamConfig = setting(factory=AdamConfig, key="extractor.dnn.adam")
    som: SOMConfig = setting(factory=SOMConfig, key="extractor.som")
    spatial: SpatialConfig = setting(factory=SpatialConfig, key="extractor.spatial")
    # held-out sequences per tool shown in the .rrd
    record_sequences: int = setting(2, NON_NEGATIVE, why="recording only")


# --------------------------------------------------------------------------- MTRNN
@dataclass
class MTRNNConfig:
    # the recurrent cell: the paper's MTRNN, or a gated cell (lstm, gru) of mtrnn.fast hidden units
    # with the same IO units, PB nodes and training, and no slow context (no Cs(0); beyond the paper)
    cell: BodyCell = setting(BodyCell.mtrnn, key="body")
    # IO size is derived: the feature count plus the moving joints (25 + 3 = 28, paper)
    # fast-context neurons Cf (assumed: 28 + 60 + 10 = the paper's 98)
    fast: int = setting(60, AT_LEAST_1, key="body")
    slow: int = setting(10, AT_LEAST_1, key="body")  # slow-context neurons Cs (assumed)
    pb: int = setting(5, AT_LEAST_1, key="body")  # parametric-bias nodes (paper)
    # time constants in steps (assumed: the paper's are lost). IO and Cf at 1 follow the input
    # within a step: at 2 and 5 (`mtrnn=paper`) the forward model's held-out feature error was
    # 0.0115 against 0.0077 (mean training sequence 0.0134; 5,000 epochs, docs/method.md)
    tau_io: float = setting(1.0, AT_LEAST_1, key="body")
    tau_fast: float = setting(1.0, AT_LEAST_1, key="body")  # (assumed, as above)
    tau_slow: float = setting(70.0, AT_LEAST_1, key="body")  # (assumed)
    # the slow context starts at zero in every sequence (EIPL's initial state) instead of at a
    # learnt per-sequence Cs(0) (the paper's): whatever Cs(0) a phase passes or fits is ignored,
    # so the motion's outcome cannot be stored there (docs/method.md, "A planted push")
    zero_cs0: bool = setting(False, key="body")
    # the slow context starts at u_s(0) = E x(0), a learnt linear encoder of the first frame (its
    # features and joints), in place of a per-sequence Cs(0): as zero_cs0, nothing per sequence can
    # store how the motion went, but the start state still sets the context (E is a body weight,
    # frozen with W, b for PB); issue 36's recipe 4, beyond the paper
    cs0_encoder: bool = setting(False, key="body")
    # the feature units predict their change, x_f(t) + sigma(u_f(t)) - 1/2, not their value
    # (beyond the paper: an untrained forward model then predicts that nothing moves)
    residual: bool = setting(False, key="body")
    # the feature units predict their change since the first frame, x_f(0) + sigma(u_f(t)) - 1/2
    # (beyond the paper: an error at one step is not carried into every later one, as a reference
    # network's readout p(0) + W_o h(t)); excludes residual
    displacement: bool = setting(False, key="body")
    # every unit reads the first frame (its features and joints) through learnt weights U, a
    # per-sequence constant input like PB (beyond the paper: the object's start stays in view
    # however the closed loop drifts); U is a body weight, frozen with W, b for PB
    start_input: bool = setting(False, key="body")
    # training feedback rate a of the joint units (0 <= a < 1, assumed), and of every IO unit
    # when feedback_features is null (the paper's training, `mtrnn=paper`); generation is closed loop
    feedback: float = setting(0.5, Range(0.0, 1.0, hi_open=True), key="body tools")
    # training feedback rate of the feature units: 1 trains them closed loop, as the model is
    # used (planning predicts images it never sees); null: mtrnn.feedback (the paper)
    feedback_features: Optional[float] = setting(1.0, UNIT, key="body tools")
    # loss weight of each joint unit against a feature unit's 1: the 3 joints, which are what
    # gets executed, count as much as the 25 features together (paper: 1)
    joint_weight: float = setting(8.0, POSITIVE, key="body tools")
    # Gaussian noise of this standard deviation added to the body's training inputs (features and
    # normalised joints), the targets kept clean: the Ogata lab's EIPL recipe (0.1, with full
    # teacher forcing, mtrnn.feedback=0 and mtrnn.feedback_features=0), beyond the paper's training
    input_noise: float = setting(0.0, NON_NEGATIVE, key="body")
    # weight of the object's predicted position in the training loss of the body and of PB
    # (phase 2), beyond the paper: loss + object_weight * mean (y_f(t) - teacher_f(t+1)) A, squared,
    # A the least-squares linear map from the features to the object's position (pixels over
    # the frame's width, as a keypoint's coordinates) on that phase's training frames: 1 counts
    # the object's two coordinates as much as the features' mean error. A spatial autoencoder
    # holds the object in one keypoint, which A picks out; the DNN spreads it over every unit
    # (0: off, the paper)
    object_weight: float = setting(0.0, NON_NEGATIVE, key="body")
    # L2 prior on the trained Cs(0) potentials (loss + cs0_penalty * mean Cs(0)^2): keeps Cs(0)
    # from storing each sequence's outcome, so the features must follow the joints (paper: 0)
    cs0_penalty: float = setting(0.0, NON_NEGATIVE, key="body")
    # body model selection: this share of the body's training sequences is set aside, never
    # trained on, and the weights kept are those whose forward-model error on it is lowest,
    # scored every select_every epochs (0: no selection, the last epoch's weights; paper)
    validation_fraction: float = setting(0.1, Range(0.0, 1.0, hi_open=True), key="body")
    # epochs between the selection scores (0: no selection)
    select_every: int = setting(500, NON_NEGATIVE, key="body")
    # recognition of the set-aside motions' Cs(0) at each selection score
    select_recognition_epochs: int = setting(200, AT_LEAST_1, key="body")
    # Adam, body weights and Cs(0) (paper training, `mtrnn=paper`: 1e-3, assumed)
    lr: float = setting(3e-3, POSITIVE, key="body tools")
    pb_lr: float = setting(1e-2, POSITIVE, key="body tools")  # Adam, PB values and weights, and recognition
    # BPTT updates, body phase: full-batch epochs, or mini-batches of body_batch
    body_epochs: int = setting(3000, AT_LEAST_1, key="body")
    # sequences per body update; 0: every training sequence (full batch, the paper's). A fixed
    # batch makes an update cost the same however much babbling there is (mtrnn.body_sequences)
    body_batch: int = setting(0, NON_NEGATIVE, key="body")
    pb_epochs: int = setting(2000, AT_LEAST_1, key="tools")  # tools phase
    # recognition of Cs(0) / PB with every weight fixed
    recognition_epochs: int = setting(1000, AT_LEAST_1, key="body tools")
    # held-out scores: recognise from this many steps, predict the rest closed loop
    prefix_steps: int = setting(5, AT_LEAST_1, key="body tools")
    tools_cs0: ToolsCs0 = setting(ToolsCs0.shared, key="tools")  # where a tool sequence's Cs(0) comes from
    # the body's weights in the tools phase: frozen (the paper), or tuned on the tools'
    # sequences at mtrnn.lr beside PB (measures what PB alone on a frozen body cannot carry)
    tools_body: ToolsBody = setting(ToolsBody.frozen, key="tools")
    # what one PB vector belongs to in phase 2: each training sequence (the paper), or each
    # trained tool (beyond the paper: per-sequence PB also stores how each motion went, which
    # a planner then moves; recognition in phase 3 stays per sequence either way)
    pb_per: ToolsPb = setting(ToolsPb.sequence, key="tools")
    # the body learns from its own bare-hand babbling (own), so that PB is fitted on motions it
    # never trained on for every tool, the bare hand included; or from the tools' bare-hand set (shared)
    body_motions: BodyMotions = setting(BodyMotions.own, key="body")
    # which of its bare-hand sequences the body learns from: all of them, so that the paper's
    # Fig. 13 / 14 contrast (babble.select) changes only what PB is fitted on and both
    # conditions share one body; contact: the body learns from the purposeful ones too
    body_select: Select = setting(Select.all, why="enters the body's key in place of babble.select")
    # how many bare-hand sequences the body babbles and learns from (body_motions=own), shared
    # evenly among the initial poses; null: babble.sequences_per_pose per pose (paper: 150)
    body_sequences: Optional[int] = setting(None, AT_LEAST_1,
                                            why="enters the body's key through its bare-hand babbling's key")
    pb_tools: list[str] = setting(factory=lambda: ["bare", "I", "T"], key="tools")  # trained PB (paper)
    recognize_tools: list[str] = setting(factory=lambda: ["L", "J", "Y", "C"], key="tools")  # PB by recognition
    # initial weights; follows the top-level seed unless set
    seed: int = setting(II("seed"), NON_NEGATIVE, key="body tools")
    record_sequences: int = setting(2, NON_NEGATIVE, why="recording only")  # sequences shown in the .rrd


# --------------------------------------------------------------------------- tracking
@dataclass
class TrackingConfig:
    # MLflow store; conf/config.yaml makes $MLFLOW_TRACKING_URI win over this default
    uri: str = setting("sqlite:///mlflow.db", why="where runs are logged")
    experiment: str = setting("tba", why="where runs are logged")  # the MLflow experiment every run goes to
    # None: beside the SQLite file (mlartifacts/)
    artifact_location: Optional[str] = setting(None, why="where runs are logged")
    # rows of the babbling PNG contact sheet
    contact_sheet_sequences: int = setting(8, AT_LEAST_1, why="figure only")
    # babbling sequences shown in full (images, joints, 3-D) in the .rrd
    record_sequences: int = setting(4, NON_NEGATIVE, why="recording only")


@dataclass
class ReportConfig:
    """`tba stage=report`: a report of the paper's figures built from the MLflow store alone."""

    name: str = "generated"  # written to ROOT/NAME/ (reports/generated/ is not in git)
    root: str = "reports"  # the folder reports go to (relative to the working directory)
    # the experiments (conf/experiment/) reported; each needs its runs for every seed
    experiments: list[str] = field(default_factory=lambda: list(PAPER))  # the paper's (tba/experiments.py)
    seeds: Optional[list[int]] = None  # null: every seed the store holds runs of
    commit: Optional[str] = None  # take runs of this git commit (a prefix will do); null: the one commit found
    allow_mixed_commits: bool = False  # report over runs of several commits (the report says so)
    scale: Optional[str] = None  # take runs of this scale (tba.scale tag); null: the one scale found
    note: Optional[str] = None  # a remark printed at the top of the report (how the runs were made, say)


@dataclass
class PathsConfig:
    # stage results, one folder per stage and cache key ($TBA_CACHE_DIR wins)
    cache: str = setting("cache", why="where entries are stored")


# --------------------------------------------------------------------------- planning and evaluation
@dataclass
class PlanConfig:
    """The goal-image planner (tba/model/plan.py), every weight fixed."""

    # cs0: the paper's planner, as `plan`; motion: CEM over the babbling family's via-poses
    # through the forward model, with the paper's planner beside it as method `paper`. Why cs0
    # is the default (and motion the best recipe's, experiment=fig17_best): docs/benchmarks.md,
    # "Why the defaults"
    space: PlanSpace = PlanSpace.cs0
    candidates: int = setting(64, AT_LEAST_1)  # motion: candidate motions per CEM iteration, per goal
    cem_iterations: int = setting(4, AT_LEAST_1)  # motion: CEM iterations (the first is random shooting)
    elite: int = setting(8, AT_LEAST_1)  # motion: the best candidates the next iteration's Gaussian is fitted to

    # cs0 planner: Adam steps per goal, few on purpose (tuned: docs/benchmarks.md, "Why the defaults")
    iterations: int = setting(25, NON_NEGATIVE)
    lr: float = setting(0.05, POSITIVE)  # Adam learning rate on Cs(0) and PB (assumed)
    restarts: int = setting(4, AT_LEAST_1)  # starting points per goal, the best kept (assumed; GLean-style)
    optimise: list[str] = field(default_factory=lambda: ["cs0", "pb"])  # what BPTT changes: cs0 and/or pb
    # the last this many predicted frames must match the goal (1: the final one)
    loss_steps: int = setting(1, AT_LEAST_1)
    # weight of the prior that keeps Cs(0) and PB near the values training produced (a squared
    # z-score per dimension, tba/model/plan.py); 0: free search (the paper); tuned:
    # docs/benchmarks.md, "Why the defaults"
    prior: float = setting(0.1, NON_NEGATIVE)
    batch: int = setting(100, AT_LEAST_1)  # goals planned at once (one batch of batch x restarts rollouts)
    # ... and the settings of the methods built on this planner, declared in their modules
    # (replan_every, replan_iterations: tba/evaluation/methods/replan.py), merged in by tba/schema.py


@dataclass
class EvalConfig:
    """Goal sets: episodes babbled with their own seed, kept when the object moved."""

    # babbling seed of the goal episodes; must differ from `seed`. By default 1,000,003 + seed,
    # so each replicate scores its own goal set and the intervals over seeds include goal
    # sampling; set it to score every seed on one goal set
    goal_seed: int = setting(II("tba_goal_seed:${seed}"), NON_NEGATIVE, key="generate")
    goals_per_tool: int = setting(20, AT_LEAST_1, key="generate")  # goals per evaluated tool (paper scale: 100)
    # an episode is a goal when its object moved at least this far
    min_displacement_px: float = setting(2.0, NON_NEGATIVE, key="generate")
    # ... and its object starts and ends at least this many px inside the visible area (the
    # paper scores goals "in the visible area"): null, the object's radius in px (1.45 in the
    # default scene); 0, its centre inside the frame; negative, every goal kept, in view or not
    # (the rule before views were checked)
    visible_margin_px: Optional[float] = setting(None, ANY, key="generate")
    # ... and at least this share of the object's silhouette is seen in the goal image, not
    # hidden under the arm or a tool (segmentation render of the last sample; 0: not checked)
    min_seen_fraction: float = setting(0.5, UNIT, key="generate")
    # metres added to every goal's object start: the paper's Fig. 22 tests untrained positions,
    # at least 3 cm outside the trained region (babble.object_spread around scene.object.pos)
    object_offset: list[float] = setting(range=Range(-1.0, 1.0), factory=lambda: [0.0, 0.0], key="generate")
    # half-widths (m) of the goals' object starts around scene.object.pos + object_offset;
    # null: the training babbling's (babble.object_spread). [0, 0] with an offset: one untrained place
    object_spread: Optional[list[float]] = setting(None, NON_NEGATIVE, key="generate")
    # initial poses of the goal episodes (rows of moving-joint angles, rad); empty: babble.initial_poses
    initial_poses: list[list[float]] = setting(range=Range(-math.pi, math.pi), factory=list, key="generate")
    # evaluated tools
    tools: list[str] = setting(factory=lambda: ["bare", "I", "T", "L", "J", "Y", "C"], key="generate")
    # success radii (px) of the success-vs-radius curves; metrics spell them r0.5, r1, r1.5, ...
    radii: list[float] = setting(range=POSITIVE, factory=lambda: [0.5 * k for k in range(1, 17)], key="evaluate")
    # the table's and the paired tests'
    headline_radii: list[float] = setting(range=POSITIVE, factory=lambda: [2.0, 4.0], key="evaluate")
    # the methods each goal is attempted with: a module of tba/evaluation/methods/ by name (plan:
    # plan.space's planner, compared with every other; an unknown name is refused listing the
    # known ones) or package.module:ATTRIBUTE, one of your own. The default, set by tba/schema.py, is
    # the names their modules declare (Method.defaults); each method's own settings
    # (eval.oracle_candidates, eval.gp_candidates, ...) are declared in its module and merged
    # into this group by tba/schema.py
    methods: list[str] = setting(factory=list, key="generate")
    # methods besides plan compared, paired, with every other method of the run
    # (eval.compare_<method>.<other>.<tool>.r<R>.*), e.g. [outcome_gp]
    compare_also: list[str] = setting(factory=list, key="evaluate")
    # goals per tool in the filmstrips, the trajectory figure and the recording
    example_goals: int = setting(3, NON_NEGATIVE, key="evaluate")


class Cell(str, Enum):
    """The reference network's recurrent cell (tba/model/reference.py)."""

    gru = "gru"
    lstm = "lstm"


@dataclass
class LadderConfig:
    """The forward-model ladder (docs/method.md, "The forward-model ladder"): each rung's final
    object error on held-out babbling of eval.goal_seed, per tool, beside "it stays"."""

    # the tools whose ladder is climbed; each must be a tool of the tools stage (mtrnn.pb_tools,
    # mtrnn.recognize_tools), whose PB the body rung reads
    tools: list[str] = setting(II("eval.tools"), key="rungs")
    # held-out motions per initial pose, babbled with eval.goal_seed by the training protocol
    # (the goal sets' babbling, without eval's offsets); null: babble.sequences_per_pose
    heldout_per_pose: Optional[int] = setting(None, AT_LEAST_1,
                                              why="enters the keys through the held-out babbling's key")
    k: int = setting(5, AT_LEAST_1, key="rungs")  # training motions the nearest rung averages
    # the reference network (a baseline, not the paper's model; assumed: a plain GRU's sizes)
    cell: Cell = setting(Cell.gru, key="rungs")  # its recurrent cell
    hidden: int = setting(64, AT_LEAST_1, key="rungs")  # its hidden units
    epochs: int = setting(3000, AT_LEAST_1, key="rungs")  # its full-batch Adam epochs ...
    lr: float = setting(3e-3, POSITIVE, key="rungs")  # ... at this rate
    seed: int = setting(II("seed"), NON_NEGATIVE, key="rungs")  # its initial weights' seed
    # the position rung's MTRNN epochs (its other settings are mtrnn.*'s); null: mtrnn.body_epochs
    position_epochs: Optional[int] = setting(None, AT_LEAST_1, key="rungs")
    # a held-out motion counts as moved when its object ends at least this far from its start
    # (px), as a goal must ...
    moved_px: float = setting(II("eval.min_displacement_px"), NON_NEGATIVE, key="ladder")
    # ... and as still when the object is never farther than this from its start (px)
    still_px: float = setting(0.5, NON_NEGATIVE, key="ladder")


@dataclass
class Config:
    # one of tba.stages.NAMED, the one to run; it runs or reuses what it needs upstream
    stage: str = setting("babble", why="which stage runs, not what it computes")
    # set by an experiment file (conf/experiment/): runs are tagged tba.experiment with it, so a
    # report selects a figure's runs by name
    experiment_name: Optional[str] = setting(None, why="a tag on the runs")
    # stage=generate: plan for this image file instead of the goal sets
    goal_image: Optional[str] = setting(None, why="enters generate's goal-image key as the image's digest")
    seed: int = setting(0, NON_NEGATIVE, key="babble")  # drives babbling, the split, the features and the MTRNN
    # torch's threads for a stage's model work, whatever OMP_NUM_THREADS says. Not speed alone:
    # the count changes how torch splits its sums, so results differ in their last bits, and a
    # push in contact grows those into pixels (the tiny pipeline's goals land up to 10 px apart
    # at 1 and 2 threads). So it enters every key that torch computes, and a reproduction gives
    # the same numbers on any number of workers.
    threads: int = setting(1, AT_LEAST_1, key="extractor body tools rungs ladder generate evaluate")
    tool: ToolConfig = setting(factory=ToolConfig, key="babble")
    scene: SceneConfig = setting(factory=SceneConfig, key="babble")
    babble: BabbleConfig = field(default_factory=BabbleConfig)
    split: SplitConfig = setting(factory=SplitConfig, key="extractor body tools")
    features: FeaturesConfig = field(default_factory=FeaturesConfig)
    mtrnn: MTRNNConfig = field(default_factory=MTRNNConfig)
    plan: PlanConfig = setting(factory=PlanConfig, key="generate")
    eval: EvalConfig = field(default_factory=EvalConfig)
    ladder: LadderConfig = field(default_factory=LadderConfig)
    tracking: TrackingConfig = field(default_factory=TrackingConfig)
    report: ReportConfig = setting(factory=ReportConfig, why="the report reads MLflow, not the cache")
    paths: PathsConfig = field(default_factory=PathsConfig)


GOAL_SEED_BASE = 1_000_003
# before any config is composed or unpickled (worker processes import this module for its enums)
OmegaConf.register_new_resolver("tba_goal_seed", lambda seed: GOAL_SEED_BASE + int(seed), replace=True)


def to_container(cfg: DictConfig) -> dict:
    """Plain dict of `cfg`, interpolations resolved and enums as their names."""
    return OmegaConf.to_container(cfg, resolve=True, throw_on_missing=True, enum_to_str=True)


def select(cfg: DictConfig, paths: list[str]) -> dict:
    """The values at the dotted `paths` of cfg as one nested plain dict (a cache key's payload):
    select(cfg, ["seed", "babble.samples"]) -> {"seed": 0, "babble": {"samples": 30}}."""
    full = to_container(cfg)
    out: dict = {}
    for p in paths:
        node, parts = full, p.split(".")
        for part in parts:
            if not isinstance(node, dict) or part not in node:
                raise KeyError(f"config has no key {p!r}")
            node = node[part]
        target = out
        for part in parts[:-1]:
            target = target.setdefault(part, {})
        target[parts[-1]] = node
    return out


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
