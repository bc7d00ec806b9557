# @package _global_
# Paper Fig. 23: generated trajectories against the nearest training trajectories. The same
# condition as fig17, so after fig17 it is a cache hit that only re-logs the figure's run.
experiment_name: fig23
stage: evaluate
eval:
  tools: [bare, I, T, L, J, Y, C]
