# @package _global_
# Paper Fig. 17: success against radius for every tool, the planner beside its baselines.
# `features=som` for the SOM's; Figs 18-21 (filmstrips) and 23 come from the same run.
experiment_name: fig17
stage: evaluate
eval:
  tools: [bare, I, T, L, J, Y, C]
  # every default method (those tba/evaluation/methods/ declares: Method.defaults) and
  # re-planning from what the camera sees, the report's `replan` rows
  methods: ${tba_default_methods:replan}
