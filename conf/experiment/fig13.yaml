# @package _global_
# Paper Fig. 13: the PB space learnt from all babbling sequences.
experiment_name: fig13
stage: tools
babble:
  select: all
