"""The `tba` command: a Hydra application that runs one pipeline stage.

    tba stage=babble tool=T seed=3 babble.sequences_per_pose=10
    tba -m stage=babble tool=bare,I,T
"""

from __future__ import annotations

import sys
import hydra
from omegaconf import DictConfig

import tba  # noqa: F401  (GL settings before anything loads mujoco)
from tba.artifacts import ArtifactError
from tba.config import CONF_DIR, ConfigError, register_configs


def stages() -> dict:
    from tba.stages import babble, body, features, tools

    return {"babble": babble.run, "features": features.run, "body": body.run, "tools": tools.run}


def run_stage(cfg: DictConfig):
    known = stages()
    if cfg.stage not in known:
        raise ConfigError(f"stage={cfg.stage!r} is not a stage; choose one of {sorted(known)}")
    return known[cfg.stage](cfg)


@hydra.main(config_path=CONF_DIR, config_name="config", version_base="1.3")
def _main(cfg: DictConfig) -> None:
    try:
        run_stage(cfg)
    except (ConfigError, ArtifactError) as err:
        print(f"tba: error: {err}", file=sys.stderr)
        sys.exit(2)


def main() -> None:
    register_configs()
    _main()


if __name__ == "__main__":
    main()
