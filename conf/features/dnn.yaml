# Deep sand-glass autoencoder (DESIGN.md section 5): 768-1000-500-250-25 and its mirror,
# logistic units (assumed: the paper's Table 2 is lost), trained with Hessian-free
# optimisation (features.optimizer=adam for the comparison optimiser).
kind: dnn
tools: [bare, I, T]
eval_tools: [L, J, Y, C]
hidden: [1000, 500, 250]
n_features: 25
optimizer: hf
init: sparse
iterations: 50
time_budget_s: 0
eval_every: 1
heldout_fraction: 0.1
seed: 0
hf:
  damping: 1.0  # initial lambda (assumed: 45 in Martens 2010 left 10+ iterations of tiny steps here)
  max_cg: 250
  cg_eps: 5.0e-4
  warm_decay: 0.95
  precond_exponent: 0.75
  backtrack: 1.3
  weight_decay: 2.0e-5
  grad_batch: 0
  curv_batch: 1000
  precond_cases: 256
adam:
  lr: 1.0e-3
  batch: 128
  weight_decay: 0.0
