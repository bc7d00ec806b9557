# @package _global_
# How much babbling does the body model need? (a question the paper leaves open) The
# evaluation of Fig. 17 with the body learning from mtrnn.body_sequences bare-hand sequences;
# sweeps/babble_amount.yaml runs 150 (the paper's) .. 2,400 of them.
experiment_name: babble_amount
stage: evaluate
# both planners, so that the sweep's figure shows the paper's beside the motion planner
plan:
  space: motion
eval:
  tools: [bare, I, T, L, J, Y, C]
  methods: [plan, paper, none, shoot, shoot10x, nearest, oracle, replay]
