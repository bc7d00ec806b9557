# @package _global_
# The paper's sizes: 75 babbling sequences per initial pose and tool; the feature
# extractor trains on all of them (13,500 images) within a 9-minute budget on 2 cores (an HF iteration in progress finishes first).
babble:
  sequences_per_pose: 75
features:
  iterations: 1000
  time_budget_s: 540
mtrnn:
  body_epochs: 20000
  pb_epochs: 2000
  recognition_epochs: 1000
