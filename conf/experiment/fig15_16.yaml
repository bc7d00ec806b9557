# @package _global_
# Paper Figs 15-16: PB of the trained tools and of the recognised unseen ones (centroids,
# variance table), from the purposeful babbling as in the paper.
experiment_name: fig15_16
stage: tools
babble:
  select: contact
mtrnn:
  recognize_tools: [L, J, Y, C]
