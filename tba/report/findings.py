"""The summary a report opens with, written from its own numbers and claims (never by hand, so
it stays true when the runs change): which claims hold, the planner beside its baselines,
the chain from goal image to outcome with the link where the goal is lost, and the
project's choices where the paper is silent."""

from __future__ import annotations

import numpy as np
import pandas as pd

from tba.evaluation import ladder, methods
from tba.report import claims as cl
from tba.report import figures
from tba.report.text import md_table

# the chain's links (tba/evaluation/chain.py): what each measures, and its trivial answer
LINKS = {"features": ("the goal image's object, read off its features", "its usual place on training frames"),
         "fidelity": ("the forward model's final object position for the goal's own motion",
                      "it stays where it started"),
         "consistency": ("the plan's predicted final position against where its execution left the object",
                         "it stays where it started")}
LINKS_OUT = {"the method, every parameter and the data flow": "../../docs/method.md",
             "how much babbling the body needs": "../babble_amount/README.md",
             "which forward-model recipe places the object": "../forward_model/README.md"}


def mean(nums: pd.DataFrame, fig: str, q: str, feat: str = "dnn") -> float:
    """The quantity's mean over seeds (NaN when the runs lack it), from the claims' own selection."""
    v = cl._values(nums, fig, q, feat)
    return float(v.mean()) if len(v) else float("nan")


def _pct(x: float) -> str:
    return f"{100 * x:.0f} %" if np.isfinite(x) else "n/a"


def lost_link(nums: pd.DataFrame) -> str | None:
    """The first link of the chain whose median error is no better than its trivial answer's."""
    for link in LINKS:
        here, base = mean(nums, "fig17", f"chain.{link}_px.all"), mean(nums, "fig17", f"chain.{link}_baseline_px.all")
        if np.isfinite(here) and np.isfinite(base) and here >= base:
            return link
    return None


# the task's runs a summary shows: the paper's pipeline, then the best recipe beyond it
TASK_RUNS = {("fig17", "dnn"): "Fig. 17, DNN features, the paper's pipeline",
             ("fig17_best", "spatial"): "`fig17_best`, the best recipe: spatial features, the GRU body, motions searched"}


def task_runs(nums: pd.DataFrame) -> dict[tuple[str, str], str]:
    """TASK_RUNS' entries whose runs the numbers hold."""
    return {run: what for run, what in TASK_RUNS.items()
            if np.isfinite(mean(nums, run[0], f"plan.success.all.{cl.LARGE_R}", run[1]))}


def task_table(nums: pd.DataFrame, fig: str = "fig17", feat: str = "dnn") -> str:
    """The planner's success within 2 and 4 px (mean over seeds) beside the methods beyond the
    paper and the baselines, and the paper's, in `fig`'s runs on `feat` features."""
    r2, r4 = cl.SMALL_R, cl.LARGE_R
    rows = []
    for m in figures.lines(set(cl.METHODS)):  # the planners, then the baselines, as Fig. 17 draws them
        a, b = mean(nums, fig, f"{m}.success.all.{r2}", feat), mean(nums, fig, f"{m}.success.all.{r4}", feat)
        if np.isfinite(b):
            about = methods.described(m)
            rows.append({"method": (about.label or m) + (" (baseline)" if about.role == methods.Role.baseline else ""),
                         "R = 2 px": _pct(a), "R = 4 px": _pct(b),
                         "paper": "about 20-35 % / over 50 %" if m == "plan" else "-"})
    return md_table(pd.DataFrame(rows))


def ladder_table(nums: pd.DataFrame) -> list[str]:
    """Link (b) rung by rung (the forward-model ladder, Fig. 17's runs): each rung's final object
    error on held-out motions that moved the object, beside "it stays", and on those that did not."""
    rows = []
    for rung, name in ladder.WHAT.items():
        px, ratio = mean(nums, "fig17", f"ladder.{rung}.moved_px.all"), mean(nums, "fig17", f"ladder.{rung}.moved_x_stays.all")
        if np.isfinite(px):
            rows.append({"rung": f"`{rung}`", "predicts the final object position by": name,
                         "moved (px)": f"{px:.2f}", "x stays": f"{ratio:.2f}",
                         "worst tool x stays": f"{mean(nums, 'fig17', f'ladder.{rung}.worst_x_stays'):.2f}",
                         "still (px)": f"{mean(nums, 'fig17', f'ladder.{rung}.still_px.all'):.2f}"})
    if not rows:
        return []
    return ["**Link (b) rung by rung: the forward-model ladder** (held-out babbling of the goals' seed, every tool; "
            "medians, mean over seeds; docs/method.md, \"The forward-model ladder\"): where the object ends for a "
            "motion that moved it, beside \"it stays\", and how far each model places an object that did not move.\n",
            md_table(pd.DataFrame(rows)), ""]


def section(nums: pd.DataFrame, claims: pd.DataFrame, present: set[str]) -> list[str]:
    """The report's first section (markdown lines); `present` holds the report folder's
    neighbours that exist (LINKS_OUT's targets), so no link is dead."""
    held = claims[claims.holds == "yes"]
    tested = claims[claims.holds != "n/a"]
    out = ["## Summary\n",
           f"**{len(held)} of the paper's {len(claims)} claims hold here**; {len(tested)} could be tested "
           f"({len(claims) - len(tested)} lack the runs, a second seed for a paired test over seeds, or a positive "
           "control that sees what they test). Holding: "
           + ("; ".join(held.claim) or "none") + ".\n"]
    r4 = cl.LARGE_R
    plan4 = mean(nums, "fig17", f"plan.success.all.{r4}")
    for (fig, feat), what in task_runs(nums).items():
        out += [f"**The task** ({what}; every goal, mean over seeds): the share of goals whose executed "
                "outcome ends within R px of the goal's object position.\n", task_table(nums, fig, feat), ""]
    chain = []
    for link, (what, trivial) in LINKS.items():
        here, base = mean(nums, "fig17", f"chain.{link}_px.all"), mean(nums, "fig17", f"chain.{link}_baseline_px.all")
        if np.isfinite(here):
            chain.append({"link": link, "measures": what, "median error (px)": f"{here:.1f}",
                          "trivial answer": trivial, "its error (px)": f"{base:.1f}",
                          "better than it": "yes" if here < base else "**no**"})
    if chain:
        out += ["**Why the paper's pipeline falls short: the chain from goal image to outcome** (Fig. 17, DNN features), each link in pixels beside its "
                "trivial answer (medians over goals, mean over seeds; docs/method.md, \"Evaluation\").\n",
                md_table(pd.DataFrame(chain)), ""]
        lost = lost_link(nums)
        nearest = mean(nums, "fig17", f"nearest.success.all.{r4}")
        planted = mean(nums, "fig13", "silhouette.planted")
        sil = mean(nums, "fig13", "silhouette.trained")
        if lost is not None:
            pb = (f", and PB does not separate the tools (silhouette by tool {sil:.2f}; the same rows with a planted "
                  f"tool effect {planted:.2f})" if sil <= cl.CLUSTERED < planted else "")
            out.append(f"The goal is lost at the **{lost}** link: {LINKS[lost][0]} is no better than "
                       f"\"{LINKS[lost][1]}\". A planner that searches this model ends "
                       f"{'no better than' if plan4 <= nearest else 'ahead of'} the nearest training motion "
                       f"({_pct(plan4)} against {_pct(nearest)} at R = 4 px){pb}.\n")
        else:
            out.append("Every link of the chain beats its trivial answer.\n")
    out += ladder_table(nums)
    cm = mean(nums, "fig17", "cm_per_px")
    out += ["**Where the paper is lost, the project chose**: the paper's two radii are not in its text; "
            "R = 2 and 4 px stand in for them" + (f" (1 px = {cm:.2f} cm on the desk)" if np.isfinite(cm) else "")
            + "; the image, network and PB sizes are the design's (`configs.yaml` holds every value). A run's "
            "paired tests are Holm-adjusted as one family: every comparison of its planner with each other "
            "method, at each headline radius, per tool and over all tools.\n"]
    links = [f"[{text}]({target})" for text, target in LINKS_OUT.items() if target in present]
    if links:
        out.append("Further: " + "; ".join(links) + ".\n")
    return out
