# tba's primary config. Groups: scene (the simulated desk and humanoid), tool (what the
# hand holds), babble (the babbling protocol) and scale (quick | paper sizes). Any value
# can be overridden on the command line: `tba stage=babble tool=T seed=3`.
defaults:
  - tba_schema  # the structured schema (tba/config.py): unknown keys are errors
  - scene: humanoid_desk
  - tool: T
  - babble: default
  - features: dnn
  - mtrnn: default
  - scale: quick
  - _self_

stage: babble
seed: 0

tracking:
  # MLflow store: $MLFLOW_TRACKING_URI when set, else a SQLite file here
  uri: ${oc.env:MLFLOW_TRACKING_URI,"sqlite:///mlflow.db"}
  experiment: tba
  artifact_location: null  # null: beside the SQLite file (mlartifacts/)
  contact_sheet_sequences: 8
  record_sequences: 4

paths:
  cache: ${oc.env:TBA_CACHE_DIR,cache}
  runs: runs

hydra:
  job:
    chdir: false
  job_logging:
    root:
      level: WARNING  # stages print their own progress; libraries' INFO lines are noise
  callbacks:
    mlflow_parent:
      _target_: tba.tracking.MultirunParent
