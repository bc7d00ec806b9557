# @package _global_
# Paper Fig. 14: the PB space learnt from the purposeful (contact) babbling sequences only.
experiment_name: fig14
stage: tools
babble:
  select: contact
