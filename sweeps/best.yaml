# Fig. 17's task with the recipe the forward-model study found best (beyond the paper;
# docs/method.md, "The best recipe"): spatial keypoints, the GRU body tuned on the trained
# tools and the planner searching motions through it, beside dnn_vs_som's runs of the paper's
# pipeline (DNN and SOM features, the MTRNN, the paper's planner).
#   tba -m --config-dir sweeps --config-name best seed=0
defaults:
  - config
  - _self_

hydra:
  sweeper:
    params:
      scale: paper
      experiment: fig17_best
      features: spatial  # the experiment's own; named so that make reproduce starts it beside the DNN job
