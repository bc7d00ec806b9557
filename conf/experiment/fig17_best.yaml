# @package _global_
# Fig. 17 with the recipe the forward-model study found best (beyond the paper; docs/method.md,
# "The best recipe"): the spatial autoencoder's keypoints, the GRU body with PB inputs tuned on
# the trained tools (mtrnn=gru_with_tools), and the planner searching motions through it
# (plan.space=motion). The report draws its runs in Fig. 17 beside the paper's pipeline on DNN
# and SOM features (the MTRNN, the paper's planner), with claims of their own.
defaults:
  - override /features: spatial
  - override /mtrnn: gru_with_tools
experiment_name: fig17_best
stage: evaluate
plan:
  space: motion
eval:
  tools: [bare, I, T, L, J, Y, C]
  methods: [plan, none, nearest, outcome_gp, replan]
