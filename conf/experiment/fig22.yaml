# @package _global_
# Paper Fig. 22: motions from an untrained start, the object 4 cm outside every start the
# training babbling used (the bare hand cannot reach it there).
stage: evaluate
eval:
  object_offset: [0.0, 0.18]
  object_spread: [0.0, 0.0]
  tools: [T, L, Y]
