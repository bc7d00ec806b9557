# @package _global_
# Smoke-test size (the test suite uses it): the full protocol with few, short sequences
# and a small autoencoder, through the same code as the paper scale.
babble:
  sequences_per_pose: 2
  samples: 10
features:
  hidden: [64, 32]
  hf:
    iterations: 3
    max_cg: 20
    grad_batch: 0
    curv_batch: 40
    precond_cases: 16
  adam:
    epochs: 3
    batch: 16
  spatial:
    epochs: 3
    batch: 16
mtrnn:
  body_epochs: 60
  pb_epochs: 60
  recognition_epochs: 30
  prefix_steps: 3
ladder:
  epochs: 30
  hidden: 8
  position_epochs: 30
plan:
  iterations: 20
  restarts: 2
eval:
  goals_per_tool: 3
  oracle_candidates: 4
  oracle_goals_per_tool: 2
  outcome_candidates: 8
  outcome_trees: 10
  gp_candidates: 32
  example_goals: 1
