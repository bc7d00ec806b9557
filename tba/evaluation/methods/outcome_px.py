"""Method `outcome_px`: shooting through the learned outcome model, scored by the predicted
object pixel's distance from the goal image's (both through the pixel readout; see
methods/outcome.py)."""

from tba.evaluation.methods import Method
from tba.evaluation.methods import outcome

METHOD = Method("outcome_px", outcome.propose_px, uses_labels=True, label="shooting through the outcome model, by pixel",
                settings={"eval": outcome.Settings})
