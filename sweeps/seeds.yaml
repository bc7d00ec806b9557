# Independent replicates of the whole pipeline (babbling, split, features, MTRNN) for one
# experiment: each seed re-babbles and retrains everything.
#   tba -m --config-dir sweeps --config-name seeds experiment=fig17 scale=paper
defaults:
  - config
  - _self_

hydra:
  sweeper:
    params:
      seed: 0,1,2
