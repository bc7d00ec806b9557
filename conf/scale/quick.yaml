# @package _global_
# A quick scale for trying things out (the main job, `make run`): the same protocol with a
# third of the paper's sequences, and shorter training.
babble:
  sequences_per_pose: 25
features:
  hf:
    iterations: 40
  adam:
    epochs: 60
  spatial:
    epochs: 8
mtrnn:
  body_epochs: 1500
  pb_epochs: 800
  recognition_epochs: 400
ladder:
  epochs: 500  # the ladder's networks: a trial's budget, not a measurement's (paper: 3,000)
  position_epochs: 500
