# A SLURM cluster through hydra-submitit-launcher: one job per sweep point, submitted as
# a job array. `tba -m hydra/launcher=slurm hydra.launcher.partition=NAME ...`
# Every job logs to the MLflow server named by $MLFLOW_TRACKING_URI (sbatch passes the
# submitting shell's environment on) and shares the stage cache in $TBA_CACHE_DIR, which
# must then lie on a filesystem every node sees (README, "A SLURM cluster").
# hydra-submitit-launcher 1.2.0 (the newest release) lacks the srun_args / use_srun keys its
# documentation shows: add them with a leading +, e.g. +hydra.launcher.use_srun=false.
defaults:
  - submitit_slurm

timeout_min: 240  # one paper-scale job: at most the features stage (~15 min on 2 cores) plus evaluation
cpus_per_task: 2  # what every timing in the README was measured with
mem_gb: 8
array_parallelism: 64
