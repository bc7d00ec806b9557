# @package _global_
# A quick scale for trying things out: same protocol, fewer sequences.
babble:
  sequences_per_pose: 10
features:
  iterations: 20
