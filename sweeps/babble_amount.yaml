# The body's bare-hand babbling from the paper's 150 sequences to 16x as many, everything
# else fixed (features, goal sets): held-out fidelity, planner success and each stage's time
# against the amount. The tools' babbling and the features are shared by every job.
#   tba -m --config-dir sweeps --config-name babble_amount scale=paper
defaults:
  - config
  - _self_

# one update draws 135 sequences (the paper amount's training set): an update costs the same
# at every amount, so the body stage's time grows with the babbling, not with the updates
mtrnn:
  body_batch: 135

hydra:
  sweeper:
    params:
      experiment: babble_amount
      mtrnn.body_sequences: 150,300,600,1200,2400
