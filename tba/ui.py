"""MLflow's UI on a tba store, opened on experiment `tba`'s runs table:

    python -m tba.ui                        # sqlite:///mlflow.db (or $MLFLOW_TRACKING_URI) on :5000
    python -m tba.ui --port 5001 --experiment tba

MLflow 3.18's UI opens every experiment on its GenAI pages (traces, evaluations) unless its
address says `workflowType=machine_learning` or the reader once chose "Model training" in its
side bar (kept by the browser); the experiment's kind (`mlflow.experimentKind`, which tba sets)
no longer decides. This prints the address that opens the runs table, then serves the UI.
"""

from __future__ import annotations

import argparse
import os
import sys


def link(base: str, experiment_id: str) -> str:
    """The UI's address of an experiment's runs table."""
    return f"{base.rstrip('/')}/#/experiments/{experiment_id}/runs?workflowType=machine_learning"


def command(uri: str, host: str, port: int) -> list[str]:
    return [sys.executable, "-m", "mlflow", "ui", "--backend-store-uri", uri, "--host", host, "--port", str(port),
            "--workers", "1"]


def main(argv: list[str] | None = None) -> None:
    from types import SimpleNamespace

    from tba import tracking
    from tba.config import ConfigError

    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--host", default="127.0.0.1")
    ap.add_argument("--port", type=int, default=5000)
    ap.add_argument("--experiment", default="tba")
    args = ap.parse_args(argv)
    uri = os.environ.get("MLFLOW_TRACKING_URI", "sqlite:///mlflow.db")
    try:
        store = SimpleNamespace(uri=uri, experiment=args.experiment, artifact_location=None)
        tracking.check_store(store)
        exp = tracking.client_for(store).get_experiment_by_name(args.experiment)
    except (ConfigError, tracking.StoreError) as err:
        raise SystemExit(f"tba.ui: error: {err}") from None
    if exp is None:
        raise SystemExit(f"tba.ui: error: the store {uri} has no experiment {args.experiment!r}: run a stage first "
                         f"(make run)")
    print(f"MLflow UI for {uri}: open {link(f'http://{args.host}:{args.port}', exp.experiment_id)}", flush=True)
    cmd = command(uri, args.host, args.port)
    os.execv(cmd[0], cmd)


if __name__ == "__main__":
    main()
