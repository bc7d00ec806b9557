# Self-organising map baseline (DESIGN.md section 5): a 5x5 map gives 25 features, the
# DNN's width. The paper compared two map sizes (lost in its text): sweep som.rows/cols.
kind: som
tools: [bare, I, T]
eval_tools: [L, J, Y, C]
n_features: 25  # must equal som.rows * som.cols
iterations: 30
seed: 0
heldout_fraction: 0.1
som:
  rows: 5
  cols: 5
  sigma_start: 0.0
  sigma_end: 0.5
