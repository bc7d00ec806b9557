# The paper's Figs 13 and 14: the PB space learnt from all babbling sequences vs from the
# sequences in which hand or tool touched the object, both on one body (mtrnn.body_select=all).
# One nested MLflow run per condition:
#   tba -m --config-dir sweeps --config-name pb_all_vs_contact
defaults:
  - config
  - _self_

stage: tools

hydra:
  sweeper:
    params:
      babble.select: all,contact
