# The forward-model study (issue 36): every body recipe of conf/mtrnn/ on DNN and spatial
# features, each through Fig. 17's evaluation; reports/forward_model/ is its table and figure
# (python -m tba.report.forward_model). The babbling, the goal sets and each feature
# extractor are shared by the recipes.
#   tba -m --config-dir sweeps --config-name forward_model scale=paper seed=1
defaults:
  - config
  - _self_

hydra:
  sweeper:
    params:
      experiment: forward_model
      features: dnn,spatial
      mtrnn: default,paper,eipl,with_tools,object,zero_cs0,cs0_encoder,gru,gru_with_tools
