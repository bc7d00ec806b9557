# The paper's remaining figures on one seed, with the DNN features (the paper's): PB with
# all vs contact babbling (Figs 13, 14), PB of trained and recognised tools (15, 16), the
# untrained start (22) and the trajectories (23). After dnn_vs_som every upstream stage they
# need but fig13's and fig14's PB fits is a cache hit.
#   tba -m --config-dir sweeps --config-name paper_dnn seed=0
defaults:
  - config
  - _self_

hydra:
  sweeper:
    params:
      scale: paper
      experiment: fig13,fig14,fig15_16,fig18_22,fig23
