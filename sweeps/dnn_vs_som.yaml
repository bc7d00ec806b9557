# The experiments that compare the feature extractors on one seed: Figs 10-12 (the
# extractors themselves) and Fig. 17 (the task), each with DNN and SOM features.
#   tba -m --config-dir sweeps --config-name dnn_vs_som seed=0
defaults:
  - config
  - _self_

hydra:
  sweeper:
    params:
      scale: paper
      experiment: fig10_12,fig17
      features: dnn,som
