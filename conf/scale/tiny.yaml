# @package _global_
# Smoke-test size (the test suite uses it): the full protocol with few, short sequences.
babble:
  sequences_per_pose: 2
  samples: 10
