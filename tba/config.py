"""The config schema: every setting's type, default and meaning, in one place.

Hydra merges the YAML files of conf/ into these dataclasses, so a misspelt key or a value
of the wrong type is an error naming the key. Each default is declared once: here, or (for
fields left MISSING here) in the group option file that describes one choice, such as the
scene (conf/scene/) or a tool (conf/tool/). Scale and experiment files only override.
Allowed ranges live in tba/validate.py, which checks the whole config before any work.

Seeds: the top-level `seed` drives every stage; `split.seed`, `features.seed` and
`mtrnn.seed` follow it unless set, so `seed=1,2,3` gives three independent replicates.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import Enum
from pathlib import Path
from typing import Optional

from hydra.core.config_store import ConfigStore
from omegaconf import II, MISSING, DictConfig, OmegaConf

from tba.experiments import PAPER

CONF_DIR = str(Path(__file__).resolve().parent.parent / "conf")


class ConfigError(ValueError):
    """A config value that composes but makes no sense (e.g. a negative length)."""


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

    length: float = MISSING  # runs this far from (x, y) in direction `angle`
    width: float = MISSING  # across the direction of travel
    x: float = 0.0  # start point, out of the hand
    y: float = 0.0  # start point, to the hand's left
    angle: float = 0.0  # degrees, counter-clockwise from the hand's x axis


@dataclass
class ToolConfig:
    name: str = MISSING  # what runs, tags and figures call it
    segments: list[Segment] = MISSING  # boxes; the bare hand has none
    thickness: float = 0.03  # vertical extent of every segment (m)
    height: float = 0.04  # segment centre above the desk (m): below the object's top
    mass: float = 0.1  # whole tool (kg), spread over segments by volume
    # rendered brightness, 0..1: one level for every tool, black against the mid-gray desk
    # (0.4), the bright arm (0.8) and the white object, so that tools differ by shape alone
    gray: float = 0.0


# --------------------------------------------------------------------------- scene
@dataclass
class JointConfig:
    name: str = MISSING  # the MuJoCo joint's name
    body: str = MISSING  # the arm link the joint moves: upper_arm, forearm or hand
    axis: list[float] = MISSING  # in that link's frame
    range: list[float] = MISSING  # [low, high] radians: a human range of motion (assumed)
    moving: bool = False  # moving joints are driven by babbling; the rest are held at `fixed`
    fixed: float = 0.0  # the angle a held joint keeps (rad)
    kp: float = 400.0  # position-servo stiffness (moving joints only)
    kv: float = 20.0  # position-servo damping


@dataclass
class ArmConfig:
    shoulder: list[float] = MISSING  # world position of the shoulder (m)
    upper_arm_length: float = MISSING  # (m); the scene file gives adult-human sizes
    forearm_length: float = MISSING  # (m)
    hand_length: float = MISSING  # (m)
    hand_width: float = MISSING  # across the palm (m): the hand is a box hanging from the wrist
    hand_drop: float = MISSING  # the hand hangs this far below the arm plane to reach the object (m)
    upper_arm_radius: float = MISSING  # capsule radii (m), seen by the camera only
    forearm_radius: float = MISSING  # (m)
    link_mass: list[float] = MISSING  # upper arm, forearm, hand (kg)
    gray: float = MISSING  # the links' rendered brightness, 0..1
    hand_gray: float = MISSING  # the hand's
    damping: float = MISSING  # joint damping (N m s / rad)
    armature: float = MISSING  # joint armature (kg m^2)
    joints: list[JointConfig] = MISSING  # all seven, from the shoulder out


@dataclass
class CameraConfig:
    pos: list[float] = MISSING  # world position (m)
    target: list[float] = MISSING  # the point the optical axis passes through
    fovy: float = MISSING  # vertical field of view (degrees)
    width: int = MISSING  # pixels of the image the models see
    height: int = MISSING  # (paper: 32 x 24)
    supersample: int = MISSING  # render this many times larger, then area-average down


@dataclass
class ObjectConfig:
    pos: list[float] = MISSING  # (x, y) on the desk (m)
    radius: float = MISSING  # the cylinder's (m)
    height: float = MISSING  # (m)
    mass: float = MISSING  # (kg)
    friction: float = MISSING  # sliding friction with desk, hand and tool
    gray: float = MISSING  # rendered brightness, 0..1


@dataclass
class DeskConfig:
    center: list[float] = MISSING  # (x, y); the desk's top is at z = 0
    half_size: list[float] = MISSING  # (x, y) (m)
    thickness: float = MISSING  # (m)
    floor_z: float = MISSING  # a floor under the desk catches pushed-off objects
    gray: float = MISSING  # rendered brightness, 0..1


@dataclass
class PhysicsConfig:
    timestep: float = MISSING  # (s)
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
    sequences_per_pose: int = 75  # paper: 75 per initial pose, per tool
    # one row of moving-joint angles (shoulder_yaw, elbow, wrist_yaw; rad) per initial pose:
    # the paper starts left and right of the object
    initial_poses: list[list[float]] = field(default_factory=lambda: [[0.0, 1.35, 0.0], [-1.0, 0.9, 0.0]])
    pose_low: list[float] = field(default_factory=lambda: [-1.2, 0.4, -1.0])  # random poses drawn in [low, high]
    pose_high: list[float] = field(default_factory=lambda: [0.2, 1.9, 1.0])  # (rad, assumed)
    random_poses: int = 2  # paper: initial -> pose 2 -> pose 3, two quintic legs
    # each sequence's object starts uniformly in scene.object.pos +- this (m; assumed): the
    # trained region, so that tool parts other than the shaft engage the object
    object_spread: list[float] = field(default_factory=lambda: [0.08, 0.14])
    samples: int = 30  # paper: 30 samples ...
    sample_period_s: float = 0.2  # ... every 0.2 s (6 s)
    control_period_s: float = 0.01  # servo set-point update period (assumed)
    motions: Motions = Motions.tools  # set by the stages: the body stage babbles its own motions
    workers: int = 0  # processes; 0 = one per core (speed only: not in the cache key)
    chunk: int = 5  # sequences per work item (speed only)
    select: Select = Select.all  # the sequences the MTRNN learns from: all | contact (Fig. 13 vs 14)
    # contact: a tool's distinctive part touched the object, or hand or tool moved it this far (px; assumed)
    select_min_px: float = 4.0


@dataclass
class SplitConfig:
    """The one train / held-out split of every babbling data set, shared by all stages."""

    heldout_fraction: float = 0.1  # of each data set's sequences, never trained on by any stage
    seed: int = II("seed")  # which sequences; follows the top-level seed unless set


# --------------------------------------------------------------------------- features
@dataclass
class HFConfig:
    iterations: int = 50  # HF iterations: the training budget
    damping: float = 10.0  # initial Levenberg-Marquardt lambda (assumed; Martens 2010 used 45)
    max_cg: int = 30  # CG iterations per HF step at most (assumed; Martens 2010: 250)
    cg_eps: float = 5e-4  # Martens' relative-progress tolerance
    warm_decay: float = 0.95  # CG starts at this times the previous solution
    precond_exponent: float = 0.75  # M = (diag + lambda) ** exponent
    backtrack: float = 1.3  # CG iterates saved at ceil(backtrack ** j) for backtracking
    weight_decay: float = 2e-5  # L2 cost on all parameters (Martens 2010)
    boost: float = 1.5  # lambda *= boost when rho < 1/4
    drop: float = 0.6666666666666666  # lambda *= drop when rho > 3/4
    armijo: float = 1e-2  # sufficient-decrease constant of the line search (Martens & Sutskever 2012)
    line_search_steps: int = 20  # shrinks tried before a step is rejected
    line_search_shrink: float = 0.8  # step scale per shrink
    grad_batch: int = 1000  # images for the gradient (assumed); 0 = the whole training set
    curv_batch: int = 100  # images for the Gauss-Newton products, drawn from the gradient's (assumed)
    precond_cases: int = 256  # images for the preconditioner's squared gradients; 0 = no preconditioner


@dataclass
class AdamConfig:
    epochs: int = 50  # the training budget
    lr: float = 1e-3  # learning rate
    batch: int = 128  # images per mini-batch
    weight_decay: float = 0.0  # L2 penalty (torch.optim.Adam's)


@dataclass
class SOMConfig:
    rows: int = 5  # a 5x5 map gives 25 features, the DNN's width
    cols: int = 5  # features.n_features must be rows * cols
    iterations: int = 30  # batch-SOM iterations
    sigma_start: float = 0.0  # neighbourhood width at the start (map units); 0 = half the larger side
    sigma_end: float = 0.5  # ... and at the end: the width shrinks geometrically


@dataclass
class SpatialConfig:
    keypoints: int = 12  # K: features.n_features must be 2K, an (x, y) per keypoint (assumed)
    channels: list[int] = field(default_factory=lambda: [16, 16])  # encoder convolutions (assumed)
    sigma_px: float = 1.3  # the decoder's blob radius, pixels (assumed: the object is 3 px wide)
    epochs: int = 12  # Adam epochs (paper scale: held-out error below the DNN's in ~2 min on 2 cores)
    lr: float = 2e-3  # Adam's learning rate (assumed)
    batch: int = 128  # images per mini-batch (assumed)


@dataclass
class FeaturesConfig:
    kind: Kind = MISSING  # set by the group option: features=dnn | features=som | features=spatial
    tools: list[str] = field(default_factory=lambda: ["bare", "I", "T"])  # images the extractor trains on
    eval_tools: list[str] = field(default_factory=lambda: ["L", "J", "Y", "C"])  # evaluated only (unseen)
    n_features: int = MISSING  # set by the group option: 25 (paper) for dnn and som, 2K for spatial
    hidden: list[int] = field(default_factory=lambda: [1000, 500, 250])  # DNN encoder widths (assumed)
    linear_code: bool = True  # DNN: a linear code layer, as in Martens (2010) (false: logistic)
    # DNN only. Adam by default: at paper scale HF reaches 2.2x Adam's held-out error in the
    # same time (docs/method.md, "Features"); hf is the paper's method, one override away
    optimizer: Optimizer = Optimizer.adam
    init: Init = Init.sparse  # DNN only
    time_budget_s: float = 0.0  # also stop after this many seconds (machine-dependent); 0 = no limit
    eval_every: int = 1  # held-out error every this many iterations (learning curve)
    seed: int = II("seed")  # initial weights and mini-batches; follows the top-level seed unless set
    hf: HFConfig = field(default_factory=HFConfig)
    adam: AdamConfig = field(default_factory=AdamConfig)
    som: SOMConfig = field(default_factory=SOMConfig)
    spatial: SpatialConfig = field(default_factory=SpatialConfig)
    record_sequences: int = 2  # held-out sequences per tool shown in the .rrd


# --------------------------------------------------------------------------- MTRNN
@dataclass
class MTRNNConfig:
    # IO size is derived: the feature count plus the moving joints (25 + 3 = 28, paper)
    fast: int = 60  # fast-context neurons Cf (assumed: 28 + 60 + 10 = the paper's 98)
    slow: int = 10  # slow-context neurons Cs (assumed)
    pb: int = 5  # parametric-bias nodes (paper)
    # time constants in steps (assumed: the paper's are lost). IO and Cf at 1 follow the input
    # within a step: at 2 and 5 (`mtrnn=paper`) the forward model's held-out feature error was
    # 0.0115 against 0.0077 (mean training sequence 0.0134; 5,000 epochs, docs/method.md)
    tau_io: float = 1.0
    tau_fast: float = 1.0  # (assumed, as above)
    tau_slow: float = 70.0  # (assumed)
    # the slow context starts at zero in every sequence (EIPL's initial state) instead of at a
    # learnt per-sequence Cs(0) (the paper's): whatever Cs(0) a phase passes or fits is ignored,
    # so the motion's outcome cannot be stored there (docs/method.md, "A planted push")
    zero_cs0: bool = False
    # the slow context starts at u_s(0) = E x(0), a learnt linear encoder of the first frame (its
    # features and joints), in place of a per-sequence Cs(0): as zero_cs0, nothing per sequence can
    # store how the motion went, but the start state still sets the context (E is a body weight,
    # frozen with W, b for PB); issue 36's recipe 4, beyond the paper
    cs0_encoder: bool = False
    # the feature units predict their change, x_f(t) + sigma(u_f(t)) - 1/2, not their value
    # (beyond the paper: an untrained forward model then predicts that nothing moves)
    residual: bool = False
    # training feedback rate a of the joint units (0 <= a < 1, assumed), and of every IO unit
    # when feedback_features is null (the paper's training, `mtrnn=paper`); generation is closed loop
    feedback: float = 0.5
    # training feedback rate of the feature units: 1 trains them closed loop, as the model is
    # used (planning predicts images it never sees); null: mtrnn.feedback (the paper)
    feedback_features: Optional[float] = 1.0
    # loss weight of each joint unit against a feature unit's 1: the 3 joints, which are what
    # gets executed, count as much as the 25 features together (paper: 1)
    joint_weight: float = 8.0
    # Gaussian noise of this standard deviation added to the body's training inputs (features and
    # normalised joints), the targets kept clean: the Ogata lab's EIPL recipe (0.1, with full
    # teacher forcing, mtrnn.feedback=0 and mtrnn.feedback_features=0), beyond the paper's training
    input_noise: float = 0.0
    # weight of the object's predicted position in the training loss of the body and of PB
    # (phase 2), beyond the paper: loss + object_weight * mean (y_f(t) - teacher_f(t+1)) A, squared,
    # A the least-squares linear map from the features to the object's position (pixels over
    # the frame's width, as a keypoint's coordinates) on that phase's training frames: 1 counts
    # the object's two coordinates as much as the features' mean error. A spatial autoencoder
    # holds the object in one keypoint, which A picks out; the DNN spreads it over every unit
    # (0: off, the paper)
    object_weight: float = 0.0
    # L2 prior on the trained Cs(0) potentials (loss + cs0_penalty * mean Cs(0)^2): keeps Cs(0)
    # from storing each sequence's outcome, so the features must follow the joints (paper: 0)
    cs0_penalty: float = 0.0
    # body model selection: this share of the body's training sequences is set aside, never
    # trained on, and the weights kept are those whose forward-model error on it is lowest,
    # scored every select_every epochs (0: no selection, the last epoch's weights; paper)
    validation_fraction: float = 0.1
    select_every: int = 500  # epochs between the selection scores (0: no selection)
    select_recognition_epochs: int = 200  # recognition of the set-aside motions' Cs(0) at each selection score
    lr: float = 3e-3  # Adam, body weights and Cs(0) (paper training, `mtrnn=paper`: 1e-3, assumed)
    pb_lr: float = 1e-2  # Adam, PB values and weights, and recognition
    body_epochs: int = 3000  # BPTT updates, body phase: full-batch epochs, or mini-batches of body_batch
    # sequences per body update; 0: every training sequence (full batch, the paper's). A fixed
    # batch makes an update cost the same however much babbling there is (mtrnn.body_sequences)
    body_batch: int = 0
    pb_epochs: int = 2000  # tools phase
    recognition_epochs: int = 1000  # recognition of Cs(0) / PB with every weight fixed
    prefix_steps: int = 5  # held-out scores: recognise from this many steps, predict the rest closed loop
    tools_cs0: ToolsCs0 = ToolsCs0.shared  # where a tool sequence's Cs(0) comes from
    # the body's weights in the tools phase: frozen (the paper), or tuned on the tools'
    # sequences at mtrnn.lr beside PB (measures what PB alone on a frozen body cannot carry)
    tools_body: ToolsBody = ToolsBody.frozen
    # what one PB vector belongs to in phase 2: each training sequence (the paper), or each
    # trained tool (beyond the paper: per-sequence PB also stores how each motion went, which
    # a planner then moves; recognition in phase 3 stays per sequence either way)
    pb_per: ToolsPb = ToolsPb.sequence
    # the body learns from its own bare-hand babbling (own), so that PB is fitted on motions it
    # never trained on for every tool, the bare hand included; or from the tools' bare-hand set (shared)
    body_motions: BodyMotions = BodyMotions.own
    # which of its bare-hand sequences the body learns from: all of them, so that the paper's
    # Fig. 13 / 14 contrast (babble.select) changes only what PB is fitted on and both
    # conditions share one body; contact: the body learns from the purposeful ones too
    body_select: Select = Select.all
    # how many bare-hand sequences the body babbles and learns from (body_motions=own), shared
    # evenly among the initial poses; null: babble.sequences_per_pose per pose (paper: 150)
    body_sequences: Optional[int] = None
    pb_tools: list[str] = field(default_factory=lambda: ["bare", "I", "T"])  # trained PB (paper)
    recognize_tools: list[str] = field(default_factory=lambda: ["L", "J", "Y", "C"])  # PB by recognition
    seed: int = II("seed")  # initial weights; follows the top-level seed unless set
    record_sequences: int = 2  # sequences shown in the .rrd


# --------------------------------------------------------------------------- tracking
@dataclass
class TrackingConfig:
    # MLflow store; conf/config.yaml makes $MLFLOW_TRACKING_URI win over this default
    uri: str = "sqlite:///mlflow.db"
    experiment: str = "tba"  # the MLflow experiment every run goes to
    artifact_location: Optional[str] = None  # None: beside the SQLite file (mlartifacts/)
    contact_sheet_sequences: int = 8  # rows of the babbling PNG contact sheet
    record_sequences: int = 4  # babbling sequences shown in full (images, joints, 3-D) in the .rrd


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
    cache: str = "cache"  # stage results, one folder per stage and cache key ($TBA_CACHE_DIR wins)


# --------------------------------------------------------------------------- planning and evaluation
@dataclass
class PlanConfig:
    """The goal-image planner (tba/model/plan.py), every weight fixed."""

    # cs0: the paper's planner, as `plan`; motion: CEM over the babbling family's via-poses
    # through the forward model, with the paper's planner beside it as method `paper`. cs0 is
    # the default because it won on goals of another seed (2000003; bare, T, L, 50 each; within
    # 2 / 4 px): cs0 21 % / 47 %, motion 11 % / 40 %
    space: PlanSpace = PlanSpace.cs0
    candidates: int = 64  # motion: candidate motions per CEM iteration, per goal
    cem_iterations: int = 4  # motion: CEM iterations (the first is random shooting)
    elite: int = 8  # motion: the best candidates the next iteration's Gaussian is fitted to

    # cs0 planner: Adam steps per goal, few on purpose. Tuned on goals of another seed (2000003): more
    # steps fit the model's prediction ever better and the executed outcome worse (300: success
    # within 4 px 0.35 for T, L, bare together, 25: 0.42), the model being the weak link
    iterations: int = 25
    lr: float = 0.05  # Adam learning rate on Cs(0) and PB (assumed)
    restarts: int = 4  # starting points per goal, the best kept (assumed; GLean-style)
    optimise: list[str] = field(default_factory=lambda: ["cs0", "pb"])  # what BPTT changes: cs0 and/or pb
    loss_steps: int = 1  # the last this many predicted frames must match the goal (1: the final one)
    # weight of the prior that keeps Cs(0) and PB near the values training produced (a squared
    # z-score per dimension, tba/model/plan.py); 0: free search (the paper). Tuned on goals of
    # another seed (2000003; bare, T, L, 50 each), the paper's planner within 2 / 4 px: 0 14 % /
    # 45 %, 0.1 21 % / 47 %, 1 18 % / 39 %
    prior: float = 0.1
    batch: int = 100  # goals planned at once (one batch of batch x restarts rollouts)
    # method `replan`: after every replan_every samples of the motion are executed, the camera
    # frames and joints seen so far re-fit Cs(0) and PB (replan_iterations Adam steps) and the
    # rest of the motion is planned again; replan_every >= babble.samples - 1: one plan, no re-planning
    replan_every: int = 5  # samples executed between two looks (assumed)
    replan_iterations: int = 25  # Adam steps per look (the planner's own count, assumed)


@dataclass
class EvalConfig:
    """Goal sets: episodes babbled with their own seed, kept when the object moved."""

    # babbling seed of the goal episodes; must differ from `seed`. By default 1,000,003 + seed,
    # so each replicate scores its own goal set and the intervals over seeds include goal
    # sampling; set it to score every seed on one goal set
    goal_seed: int = II("tba_goal_seed:${seed}")
    goals_per_tool: int = 20  # goals per evaluated tool (paper scale: 100)
    min_displacement_px: float = 2.0  # an episode is a goal when its object moved at least this far
    # ... and its object starts and ends at least this many px inside the visible area (the
    # paper scores goals "in the visible area"): null, the object's radius in px (1.45 in the
    # default scene); 0, its centre inside the frame; negative, every goal kept, in view or not
    # (the rule before views were checked)
    visible_margin_px: Optional[float] = None
    # ... and at least this share of the object's silhouette is seen in the goal image, not
    # hidden under the arm or a tool (segmentation render of the last sample; 0: not checked)
    min_seen_fraction: float = 0.5
    # metres added to every goal's object start: the paper's Fig. 22 tests untrained positions,
    # at least 3 cm outside the trained region (babble.object_spread around scene.object.pos)
    object_offset: list[float] = field(default_factory=lambda: [0.0, 0.0])
    # half-widths (m) of the goals' object starts around scene.object.pos + object_offset;
    # null: the training babbling's (babble.object_spread). [0, 0] with an offset: one untrained place
    object_spread: Optional[list[float]] = None
    # initial poses of the goal episodes (rows of moving-joint angles, rad); empty: babble.initial_poses
    initial_poses: list[list[float]] = field(default_factory=list)
    tools: list[str] = field(default_factory=lambda: ["bare", "I", "T", "L", "J", "Y", "C"])  # evaluated tools
    # success radii (px) of the success-vs-radius curves; metrics spell them r0.5, r1, r1.5, ...
    radii: list[float] = field(default_factory=lambda: [0.5 * k for k in range(1, 17)])
    headline_radii: list[float] = field(default_factory=lambda: [2.0, 4.0])  # the table's and the paired tests'
    # the methods each goal is attempted with (tba/evaluation/methods/, one module each; or
    # package.module:ATTRIBUTE for one of your own): plan (plan.space's planner, compared with
    # every other), paper and motion (the two planners by name), shoot / shoot<N>x (random
    # shooting at N times the planner's rollout-steps), nearest, none, replay, oracle, outcome_gp
    # (planning through a GP outcome model, beyond the paper), outcome, outcome_px
    methods: list[str] = field(default_factory=lambda: ["plan", "none", "shoot", "shoot10x", "nearest", "oracle",
                                                        "replay", "outcome_gp"])
    # methods besides plan compared, paired, with every other method of the run
    # (eval.compare_<method>.<other>.<tool>.r<R>.*), e.g. [outcome_gp]
    compare_also: list[str] = field(default_factory=list)
    oracle_candidates: int = 16  # simulator oracle: babbling-style motions tried in the simulator per goal
    oracle_goals_per_tool: int = 5  # ... on this many goals of each tool (the first ones)
    outcome_candidates: int = 256  # methods outcome, outcome_px: babbling-style motions per goal (assumed)
    outcome_trees: int = 300  # ... and the trees of their outcome model (tba/model/outcome.py; assumed)
    # methods outcome_gp, outcome_gp_pb: babbling-style motions per goal scored through the GP
    # outcome model (tba/model/outcome_gp.py; assumed: the density probe's count)
    gp_candidates: int = 512
    # ... and the weight of the GP's posterior variance in a candidate's score: 1, the expected
    # squared miss under the posterior (chosen a priori; seed 1's goals: 0.3-3 alike, 0 far worse)
    gp_std_weight: float = 1.0
    example_goals: int = 3  # goals per tool in the filmstrips, the trajectory figure and the recording


# the pipeline's stages in order (tba/stages/NAME.py; what each consumes: tba/stages/graph.py)
STAGES = ("babble", "features", "body", "tools", "generate", "evaluate", "report")


@dataclass
class Config:
    stage: str = "babble"  # one of STAGES, the one to run; it runs or reuses what it needs upstream
    # set by an experiment file (conf/experiment/): runs are tagged tba.experiment with it, so a
    # report selects a figure's runs by name
    experiment_name: Optional[str] = None
    goal_image: Optional[str] = None  # stage=generate: plan for this image file instead of the goal sets
    seed: int = 0  # drives babbling, the split, the features and the MTRNN
    tool: ToolConfig = field(default_factory=ToolConfig)
    scene: SceneConfig = field(default_factory=SceneConfig)
    babble: BabbleConfig = field(default_factory=BabbleConfig)
    split: SplitConfig = field(default_factory=SplitConfig)
    features: FeaturesConfig = field(default_factory=FeaturesConfig)
    mtrnn: MTRNNConfig = field(default_factory=MTRNNConfig)
    plan: PlanConfig = field(default_factory=PlanConfig)
    eval: EvalConfig = field(default_factory=EvalConfig)
    tracking: TrackingConfig = field(default_factory=TrackingConfig)
    report: ReportConfig = field(default_factory=ReportConfig)
    paths: PathsConfig = field(default_factory=PathsConfig)


# The settings that enter no stage's cache key, and why (a test fails when a setting enters no
# key and is not named here). Every other setting is in some stage's KEY (tba/stages/*.py).
KEYLESS = {
    "stage": "which stage runs, not what it computes",
    "experiment_name": "a tag on the runs",
    "goal_image": "enters generate's goal-image key as the image's digest",
    "babble.workers": "speed only", "babble.chunk": "speed only",
    "features.eval_tools": "enters the features evaluation's key as those tools' babbling keys",
    "mtrnn.body_select": "enters the body's key in place of babble.select",
    "mtrnn.body_sequences": "enters the body's key through its bare-hand babbling's key",
    # a recording is an output of the run that computed an entry: a cache hit shows that one
    "features.record_sequences": "recording only", "mtrnn.record_sequences": "recording only",
    "tracking.record_sequences": "recording only", "tracking.contact_sheet_sequences": "figure only",
    "tracking.uri": "where runs are logged", "tracking.experiment": "where runs are logged",
    "tracking.artifact_location": "where runs are logged", "paths.cache": "where entries are stored",
    "report.name": "the report reads MLflow, not the cache", "report.root": "(report)", "report.experiments": "(report)",
    "report.seeds": "(report)", "report.commit": "(report)", "report.allow_mixed_commits": "(report)",
    "report.scale": "(report)", "report.note": "(report)",
}

GOAL_SEED_BASE = 1_000_003
# before any config is composed or unpickled (worker processes import this module for its enums)
OmegaConf.register_new_resolver("tba_goal_seed", lambda seed: GOAL_SEED_BASE + int(seed), replace=True)


def register_configs() -> None:
    ConfigStore.instance().store(name="tba_schema", node=Config)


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
