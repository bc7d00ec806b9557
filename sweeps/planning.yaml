# Planner settings on fixed upstream stages: every job after the first reuses the cached
# babbling, features, body and PB (only generate and evaluate rerun).
#   tba -m --config-dir sweeps --config-name planning scale=paper
defaults:
  - config
  - _self_

stage: evaluate

hydra:
  sweeper:
    params:
      plan.iterations: 0,25,100
      plan.restarts: 1,4
