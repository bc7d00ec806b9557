# @package _global_
# A quick scale for trying things out: same protocol, fewer sequences.
babble:
  sequences_per_pose: 10
features:
  iterations: 20
mtrnn:
  body_epochs: 1000
  pb_epochs: 800
  recognition_epochs: 400
