# tba's primary config. Every setting's default and meaning is in the schema (tba/config.py);
# the groups below pick one option each: the scene, the tool in the hand, the feature
# extractor (dnn | som | spatial) and the scale (tiny | quick | paper). Override anything on the
# command line: `tba stage=babble tool=T seed=3`, `tba stage=tools features=som`.
defaults:
  - tba_schema  # the structured schema: unknown keys and ill-typed values are errors
  - scene: humanoid_desk
  - tool: T
  - babble: default
  - features: dnn
  - mtrnn: default
  - plan: default
  - eval: default
  - scale: quick
  # an experiment (conf/experiment/, `# @package _global_`) sets a figure's condition
  - experiment: null
  # what a scale changes for one experiment (conf/scale_experiment/<scale>_<experiment>.yaml)
  - optional scale_experiment: ${scale}_${experiment}
  - _self_

tracking:
  # $MLFLOW_TRACKING_URI wins over the schema's SQLite file in the working directory
  uri: ${oc.env:MLFLOW_TRACKING_URI,"sqlite:///mlflow.db"}

paths:
  cache: ${oc.env:TBA_CACHE_DIR,cache}

hydra:
  job:
    chdir: false
  job_logging:
    root:
      level: WARNING  # stages print their own progress; libraries' INFO lines are noise
  callbacks:
    mlflow_parent:
      _target_: tba.tracking.MultirunParent
    progress:
      _target_: tba.sweep.Progress
