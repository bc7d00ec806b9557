# @package _global_
# Which training of the paper's model family learns what a motion does to the object? (issue
# 36) Fig. 17's evaluation with the body recipe `mtrnn=...` on features `features=...`: the
# forward model's fidelity on the goal episodes (link (b)), the paper's planner through it, and
# the baselines a forward model must beat. sweeps/forward_model.yaml runs every recipe.
experiment_name: forward_model
stage: evaluate
eval:
  tools: [bare, I, T, L, J, Y, C]
  methods: [plan, none, nearest, outcome_gp]
