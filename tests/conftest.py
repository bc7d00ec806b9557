"""Shared fixtures: the real configs, composed with Hydra at tiny scale, in a temp dir."""

from __future__ import annotations

import os

# Float kernels differ in their last bits between CPUs (torch's AVX-512 kernels against its AVX2
# ones, MKL's paths on Intel and AMD), and a push in contact grows a last bit into centimetres:
# the stored tiny results (tests/golden.py) hold on any x86-64 CPU only with the kernels held to
# AVX2. Set before torch and numpy load; the tests' subprocesses inherit it.
for _var, _value in {"ATEN_CPU_CAPABILITY": "avx2", "MKL_CBWR": "AVX2", "MKL_ENABLE_INSTRUCTIONS": "AVX2",
                     "ONEDNN_MAX_CPU_ISA": "AVX2", "NPY_DISABLE_CPU_FEATURES": "X86_V4 AVX512_ICL AVX512_SPR"}.items():
    os.environ.setdefault(_var, _value)

import shutil
from pathlib import Path
from typing import Optional

import pytest
from hydra import compose, initialize_config_dir

import tba  # noqa: F401  (GL settings first)
from tba import pipeline
from tba.cli import CONF_DIR
from tba.schema import register_configs

register_configs()


def compose_config(*overrides: str):
    with initialize_config_dir(config_dir=CONF_DIR, version_base="1.3"):
        return compose("config", overrides=list(overrides))


def planted_edit(tmp_path: Path, monkeypatch, module: Optional[str], text: str = "\n\ndef _planted():\n    return 1\n"
                 ) -> Path:
    """A copy of the tba source tree under tmp_path, with `text` (default: a function) appended
    to `module` (None: unedited), which cache keys hash from then on (tba.cache.PACKAGE)."""
    from tba import cache

    tree = tmp_path / "tba"
    source = Path(cache.__file__).resolve().parent  # the checkout's tree, not an earlier edit's copy
    shutil.copytree(source, tree, ignore=shutil.ignore_patterns("__pycache__"))
    if module is not None:
        f = tree.joinpath(*module.split(".")[1:]).with_suffix(".py")
        f.write_text(f.read_text() + text)
    monkeypatch.setattr(cache, "PACKAGE", tree)
    return tree


@pytest.fixture(scope="session")
def tracking_uri(tmp_path_factory) -> str:
    # one SQLite store for the session: creating MLflow's schema costs seconds
    return f"sqlite:///{tmp_path_factory.mktemp('mlflow') / 'mlflow.db'}"


@pytest.fixture
def make_cfg(tmp_path: Path, tracking_uri: str):
    """make_cfg('tool=I', ...) -> the composed config at tiny scale, writing under tmp_path."""

    def make(*overrides: str):
        return compose_config(
            "scale=tiny",
            "babble.workers=1",
            f"paths.cache={tmp_path / 'cache'}",
            f"tracking.uri={tracking_uri}",
            f"tracking.artifact_location={tmp_path.parent / 'artifacts'}",
            "tracking.record_sequences=2",
            *overrides,
        )

    return make


@pytest.fixture(scope="session")
def tiny_pipeline(tmp_path_factory, tracking_uri):
    """One tiny run of the tools stage (and so of babble, features and body) shared by the
    stage tests: unseen tools L and C only, to keep it short."""

    cfg = tiny_pipeline_config(tmp_path_factory.mktemp("pipeline") / "cache", tracking_uri)
    return cfg, pipeline.run("tools", cfg, quiet=True)


def tiny_pipeline_config(cache: Path, tracking_uri: str, *overrides: str):
    """The tiny pipeline's config (tests/golden.py stores its results from this one too)."""
    return compose_config("stage=tools", "scale=tiny", "babble.workers=1", f"paths.cache={cache}",
                          f"tracking.uri={tracking_uri}", "mtrnn.recognize_tools=[L,C]", "features.eval_tools=[L,C]",
                          *overrides)


def pytest_collection_modifyitems(items):
    # For `pytest -n 2 --dist loadgroup` (make test): every test that uses the tiny pipeline
    # runs on one worker, so that session fixture is built once rather than once per worker;
    # the others stay together by file, as --dist loadfile keeps their module fixtures built once.
    for item in items:
        group = "tiny_pipeline" if "tiny_pipeline" in item.fixturenames else item.nodeid.split("::")[0]
        item.add_marker(pytest.mark.xdist_group(group))
