# @package _global_
# The paper's sizes: 75 babbling sequences per initial pose and tool.
babble:
  sequences_per_pose: 75
