# @package _global_
# The paper's sizes: 75 babbling sequences per initial pose and tool. Training budgets are
# counts, so results do not depend on the machine's speed; on 2 cores each extractor's
# budget takes about 9 minutes (Adam 130 epochs, HF 220 iterations: equal wall-clock time).
babble:
  sequences_per_pose: 75
features:
  hf:
    iterations: 220
  adam:
    epochs: 130
mtrnn:
  body_epochs: 20000
  pb_epochs: 2000
  recognition_epochs: 1000
eval:
  goals_per_tool: 100  # the issue's paper-scale goal count (the paper's is lost)
  oracle_candidates: 32
  oracle_goals_per_tool: 20
ladder:
  position_epochs: 3000  # the reference network's budget, not the body's 20,000: 7 tools' MTRNNs in minutes
