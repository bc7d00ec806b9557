# @package _global_
# Paper Figs 10-12: the feature extractors. SOM reference vectors, DNN reconstructions per
# tool, reconstruction error and object-position probes, each beside its trivial baseline.
# One condition per run: `tba experiment=fig10_12 features=som` for the SOM.
experiment_name: fig10_12
stage: features
