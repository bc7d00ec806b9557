# Babbling data for all seven tools at paper scale, one nested MLflow run per tool:
#   tba -m --config-dir sweeps --config-name babble_all_tools
# (any override still works: append e.g. scale=quick or seed=1)
defaults:
  - config
  - _self_

hydra:
  sweeper:
    params:
      tool: bare,I,T,L,J,Y,C
      scale: paper
