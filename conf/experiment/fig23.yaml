# @package _global_
# Paper Fig. 23: generated trajectories against the nearest training trajectories. Fig. 17's
# condition, methods included, under its own name: after fig17 its evaluation is a cache hit
# that only re-logs the figure's run (a method list of its own would plan and execute the
# 700 goals again, 9.5 CPU-minutes a seed at paper scale).
defaults:
  - fig17
  - _self_

experiment_name: fig23
