# @package _global_
# Paper Figs 18-22: example motions per tool (Figs 18-21 come from fig17's run) and, here,
# Fig. 22: motions from an untrained start, the object 4 cm outside every start the
# training babbling used (the bare hand cannot reach it there).
experiment_name: fig18_22
stage: evaluate
eval:
  object_offset: [0.0, 0.18]
  object_spread: [0.0, 0.0]
  tools: [T, L, Y]
