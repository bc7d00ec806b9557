"""The experiments, declared once: the paper's figures as the report draws them, section by
section, and the studies beyond the paper. Each is conf/experiment/NAME.yaml (what it sets) and
the tag `tba.experiment` of its runs; the report's defaults, its sections, `make reproduce`'s
jobs (checked by tests/test_reproduce.py) and the tests read this list.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Experiment:
    name: str
    features: tuple[str, ...] = ("dnn",)  # the extractors the report needs its runs with (the SOM: the paper's baseline)
    # an evaluation of the goal-image task: its runs hold success per method and radius, the
    # paired comparisons and the chain, and the report tabulates them alike
    task: bool = False


@dataclass(frozen=True)
class Section:
    title: str
    shows: str  # what the paper's figure shows, for a reader of the report
    experiments: tuple[Experiment, ...]


SECTIONS = (
    Section("Figs 10-12: feature extraction, SOM vs DNN",
            "SOM reference vectors (Fig. 10), DNN and SOM reconstructions of held-out images (Fig. 11, here of a "
            "trained and an unseen tool), and reconstruction error and the moved object's position from the features, "
            "each beside its trivial baseline (Fig. 12).",
            (Experiment("fig10_12", ("dnn", "som")),)),
    Section("Figs 13-14: PB space with all babbling vs contact-only babbling",
            "PCA of the trained tools' PB (bare hand, I, T), from all babbling sequences (Fig. 13) and from those in "
            "which hand or tool touched the object (Fig. 14). Silhouette: 1 separated clusters, 0 overlap; the "
            "shuffled-tools silhouette is its chance level. `residual.before.*` / `.after.*`: the body's error on the "
            "trained tools' training sequences before PB (PB at zero) and after, split into the share common to a "
            "tool, to a motion across tools, and the rest (tba/model/decomposition.py); a tool share near its chance "
            "level gives PB no tool effect to learn.",
            (Experiment("fig13"), Experiment("fig14"))),
    Section("Figs 15-16: PB of trained and recognised tools",
            "PB of every sequence, trained tools fitted and unseen tools (L, J, Y, C) recognised with the weights "
            "fixed; each tool's centroid per seed against the shuffled-label null (Fig. 16); the paper's variance "
            "table beside this project's.",
            (Experiment("fig15_16"),)),
    Section("Fig. 17: success against radius",
            "Share of goals whose object ends within R px of the goal's position, the planner beside its baselines "
            "(no motion, random shooting with the learned model at 1x and 10x the planner's rollouts, the nearest "
            "training motion, a simulator oracle, the goal's own motion replayed), DNN and SOM features side by side. "
            "Beyond the paper, `fig17_best` is the same task with the recipe the forward-model study found best: "
            "spatial keypoints, a GRU body with PB inputs tuned on the trained tools, and a planner that searches "
            "motions through it (docs/method.md, \"The best recipe\"). "
            "The figure draws the planners against no motion, the nearest motion and the oracle, with the paper's "
            "reported ranges at R = 2 and 4 px; the tables hold every method.",
            (Experiment("fig17", ("dnn", "som"), task=True), Experiment("fig17_best", ("spatial",), task=True))),
    Section("Figs 18-22: example motions, and from an untrained start",
            "Goal, predicted and executed frames for each tool (Figs 18-21, from fig17's DNN run), and goals whose "
            "object starts 4 cm outside every start the training babbling used (Fig. 22).",
            (Experiment("fig18_22", task=True),)),
    Section("Fig. 23: generated against training trajectories",
            "Generated joint trajectories beside their nearest training trajectories and the distribution of that "
            "distance.",
            (Experiment("fig23"),)),
)
PAPER: dict[str, Experiment] = {e.name: e for s in SECTIONS for e in s.experiments}
TASKS = tuple(name for name, e in PAPER.items() if e.task)


def section_of(name: str) -> Section:
    """The report section that shows experiment `name`."""
    return next(s for s in SECTIONS if any(e.name == name for e in s.experiments))
# questions the paper leaves open, each a sweep of its own (sweeps/NAME.yaml) and a study
# module tba/report/NAME.py that turns its runs into a table and a figure
STUDIES = ("babble_amount", "forward_model")
