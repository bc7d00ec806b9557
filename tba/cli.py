"""The `tba` command: a Hydra application that runs one pipeline stage.

    tba stage=babble tool=T seed=3 babble.sequences_per_pose=10
    tba -m stage=babble tool=bare,I,T

The whole config is checked before any work (tba/validate.py); a bad value exits with
status 2 and a message naming its key.
"""

from __future__ import annotations

import signal
import sys

import hydra
from omegaconf import DictConfig

import tba  # noqa: F401  (GL settings before anything loads mujoco)
from tba.artifacts import ArtifactError
from tba.config import CONF_DIR, ConfigError
from tba.schema import register_configs
from tba.tracking import StoreError


def run_stage(cfg: DictConfig):
    from tba import pipeline

    return pipeline.run(pipeline.requested(cfg), cfg)


def _terminated(signum, frame) -> None:
    # SIGTERM (scancel, a job's time limit, `kill`): unwind, so that every open MLflow run is
    # closed KILLED and every cache entry's lock released, instead of dying mid-write
    from tba.tracking import Terminated

    raise Terminated(f"terminated by signal {signum}")


@hydra.main(config_path=CONF_DIR, config_name="config", version_base="1.3")
def _main(cfg: DictConfig) -> None:
    try:  # the job's own process: also where a launcher (submitit, joblib) runs it
        signal.signal(signal.SIGTERM, _terminated)
    except ValueError:  # not the main thread: leave signals to whoever owns it
        pass
    try:
        run_stage(cfg)
    except (ConfigError, ArtifactError, StoreError) as err:
        print(f"tba: error: {err}", file=sys.stderr)
        sys.exit(2)


def main() -> None:
    # a line as it happens, to a terminal or a log file alike (block buffering holds a long
    # stage's lines until it exits)
    sys.stdout.reconfigure(line_buffering=True)
    register_configs()
    _main()


if __name__ == "__main__":
    main()
