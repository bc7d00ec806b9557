# @package _global_
# Paper Fig. 13: the PB space learnt from all babbling sequences.
stage: tools
babble:
  select: all
