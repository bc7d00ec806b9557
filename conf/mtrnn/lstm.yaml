# Issue 46 (beyond the paper): the body as an LSTM with PB inputs (tba/model/gated.py), the
# cell the paper's lab uses today (EIPL's SARNN), trained as the forward model `mtrnn=forward`
# trains the MTRNN: joints teacher-forced and weighted almost nothing, each feature unit
# predicting its change since the first frame. It has no slow context, so no Cs(0): the paper's
# planner (plan.space=cs0) searches PB alone on it. `mtrnn=gru` is the same with a GRU.
defaults:
  - forward
  - _self_
cell: lstm
