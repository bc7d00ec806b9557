# Issue 46 (beyond the paper): `mtrnn=lstm` with a GRU cell, the ladder's reference network's
# cell, given PB inputs and the body's IO units (tba/model/gated.py).
defaults:
  - lstm
  - _self_
cell: gru
