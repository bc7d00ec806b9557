# @package _global_
# The paper's sizes: 75 babbling sequences per initial pose and tool; the feature
# extractor trains on all of them (13,500 images) within a 9.5-minute budget on 2 cores.
babble:
  sequences_per_pose: 75
features:
  iterations: 1000
  time_budget_s: 570
mtrnn:
  body_epochs: 20000
  pb_epochs: 2000
  recognition_epochs: 1000
