"""The MLflow dashboard as its user reads it: through a real `mlflow server`'s REST API (what
the UI reads; slow, in `make test-slow`) and in a real browser (`make test-ui`: Debian's
chromium driven by playwright's Python client)."""

from __future__ import annotations

import os
import shutil
import socket
import subprocess
import sys
from pathlib import Path

import mlflow
import pytest
import requests

from tba import server, ui

TINY = ("scale=tiny", "babble.workers=1")


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _tba(tmp: Path, uri: str, *args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "tba.cli", *args, *TINY, f"paths.cache={tmp / 'cache'}",
                           f"hydra.run.dir={tmp / 'outputs'}"], cwd=tmp, env={**os.environ, "MLFLOW_TRACKING_URI": uri},
                          capture_output=True, text=True, stdin=subprocess.DEVNULL, timeout=900)


@pytest.fixture(scope="module")
def served(tmp_path_factory):
    """A tiny body trained through a real `mlflow server` (babble and features nested in it)."""
    tmp = tmp_path_factory.mktemp("dashboard")
    port = _free_port()
    proc = subprocess.Popen(server.command(tmp / "server", "127.0.0.1", port), cwd=tmp, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL, stdin=subprocess.DEVNULL)
    uri = f"http://127.0.0.1:{port}"
    try:
        server.wait_until_up(uri)
        out = _tba(tmp, uri, "stage=body")
        assert out.returncode == 0, out.stderr[-3000:]
        yield tmp, uri
    finally:
        proc.terminate()
        proc.wait(timeout=30)


def _api(uri: str, endpoint: str, **params) -> dict:
    got = requests.get(f"{uri}/api/2.0/mlflow/{endpoint}", params=params, timeout=30)
    got.raise_for_status()
    return got.json()


def _runs(uri: str, experiment_id: str) -> dict[str, dict]:
    got = requests.post(f"{uri}/api/2.0/mlflow/runs/search", json={"experiment_ids": [experiment_id],
                                                                   "max_results": 1000}, timeout=30)
    got.raise_for_status()
    runs = got.json()["runs"]
    return {next(t["value"] for t in r["data"]["tags"] if t["key"] == "tba.stage"): r for r in runs}


@pytest.mark.slow
def test_the_rest_api_gives_the_experiments_kind_headline_metrics_datasets_and_a_loadable_body(served):
    _, uri = served
    exp = _api(uri, "experiments/get-by-name", experiment_name="tba")["experiment"]
    assert {t["key"]: t["value"] for t in exp["tags"]}["mlflow.experimentKind"] == "custom_model_development"
    runs = _runs(uri, exp["experiment_id"])
    assert {"babble", "features", "body"} <= set(runs)
    for stage, r in runs.items():
        assert len({m["key"] for m in r["data"]["metrics"]}) <= 100, stage
    body = runs["body"]
    metrics = {m["key"] for m in body["data"]["metrics"]}
    assert {"body.heldout_mse", "body.baseline.mean_sequence_mse", "body.fidelity.final_px",
            "body.fidelity.baseline.start_px"} <= metrics  # each headline beside its trivial baseline
    # the data sets it learnt from, each named with its cache key as digest and its entry as source
    used = {d["dataset"]["name"]: d for d in body["inputs"]["dataset_inputs"]}
    assert {"features", "babble-bare"} <= set(used)
    # the extractor's key: what results built on it depend on (the features run's own entry adds its evaluation)
    features_key = next(t["value"] for t in runs["features"]["data"]["tags"] if t["key"] == "tba.extractor_key")
    assert used["features"]["dataset"]["digest"] == features_key
    assert "cache/features/" in used["features"]["dataset"]["source"]
    # its model, as MLflow's PyTorch flavour, loaded back over HTTP from the run id alone
    files = {f["path"] for f in _api(uri, "artifacts/list", run_id=body["info"]["run_id"], path="body")["files"]}
    assert "body/MLmodel" in files
    mlflow.set_tracking_uri(uri)
    try:
        model = mlflow.pytorch.load_model(f"runs:/{body['info']['run_id']}/body")
    finally:
        mlflow.set_tracking_uri(None)
    assert sum(p.numel() for p in model.parameters()) > 0 and hasattr(model, "sizes")


CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"


@pytest.mark.ui
def test_mlflow_ui_opens_experiment_tba_on_its_runs_table_and_a_run_page_shows_its_figures(tmp_path):
    playwright = pytest.importorskip("playwright.sync_api", reason="make test-ui installs playwright")
    if not Path(CHROMIUM).exists():
        pytest.fail("no chromium: `make test-ui` installs Debian's chromium")
    db = tmp_path / "mlflow.db"
    out = _tba(tmp_path, f"sqlite:///{db}", "stage=babble", "tool=T")  # a run with a figure, as make run leaves
    assert out.returncode == 0, out.stderr[-3000:]
    client = mlflow.MlflowClient(f"sqlite:///{db}")
    exp = client.get_experiment_by_name("tba")
    run = client.search_runs([exp.experiment_id])[0]
    port = _free_port()
    proc = subprocess.Popen([sys.executable, "-m", "tba.ui", "--port", str(port)], cwd=tmp_path,
                            env={**os.environ, "MLFLOW_TRACKING_URI": f"sqlite:///{db}"}, stdout=subprocess.PIPE,
                            stderr=subprocess.DEVNULL, stdin=subprocess.DEVNULL, text=True)
    base = f"http://127.0.0.1:{port}"
    try:
        said = proc.stdout.readline()
        assert ui.link(base, exp.experiment_id) in said  # the address it prints ...
        server.wait_until_up(base)
        with playwright.sync_playwright() as p:
            browser = p.chromium.launch(executable_path=CHROMIUM, args=["--no-sandbox"])
            page = browser.new_page(viewport={"width": 1400, "height": 900})
            page.goto(ui.link(base, exp.experiment_id))  # ... opens the runs table, with the run
            page.get_by_text("1 matching run").first.wait_for(timeout=60_000)
            page.get_by_text(run.info.run_name).first.wait_for(timeout=10_000)
            # the control: MLflow 3.18 opens a plain experiment address on its GenAI overview
            page.goto(f"{base}/#/experiments/{exp.experiment_id}")
            page.wait_for_url("**/overview?workflowType=genai", timeout=60_000)
            assert page.get_by_text("1 matching run").count() == 0
            page.goto(f"{base}/#/experiments/{exp.experiment_id}/runs/{run.info.run_id}/artifacts")
            page.get_by_text("figures", exact=True).first.click(timeout=60_000)
            page.get_by_text("contact_sheet_T.png").first.click(timeout=60_000)
            shown = page.locator("img[alt='figures/contact_sheet_T.png']").first
            shown.wait_for(timeout=60_000)
            assert shown.evaluate("i => i.naturalWidth") > 100  # the figure itself, decoded
            browser.close()
    finally:
        proc.terminate()
        proc.wait(timeout=30)
