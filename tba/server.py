"""An MLflow tracking server for a lab's sweeps: one SQLite backend and one artifact folder
that every job, on any machine that can reach it, logs to.

    python -m tba.server --root /shared/tba-mlflow            # http://127.0.0.1:5000
    python -m tba.server --root /shared/tba-mlflow --host 0.0.0.0 --port 5000

Jobs then log with MLFLOW_TRACKING_URI=http://HOST:PORT; the server stores artifacts
itself (it proxies them), so jobs need no access to the artifact folder. It binds to the
loopback address unless told otherwise: MLflow's server has no authentication, so expose
it only on a network you trust (or through an SSH tunnel).
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path


def command(root: str | Path, host: str = "127.0.0.1", port: int = 5000) -> list[str]:
    """The `mlflow server` command line for a store under `root`."""
    root = Path(root).expanduser().resolve()
    return [sys.executable, "-m", "mlflow", "server",
            "--backend-store-uri", f"sqlite:///{root / 'mlflow.db'}",
            "--artifacts-destination", str(root / "mlartifacts"), "--serve-artifacts",
            "--host", host, "--port", str(port), "--workers", "1"]


def wait_until_up(uri: str, seconds: float = 60.0) -> None:
    """Return once the server at `uri` answers its health check; raise after `seconds`."""
    import time

    import requests

    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        try:
            if requests.get(uri + "/health", timeout=1).ok:
                return
        except requests.RequestException:
            pass
        time.sleep(0.5)
    raise TimeoutError(f"the MLflow server at {uri} did not answer within {seconds:.0f} s")


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--root", default="mlflow-server", help="folder of the SQLite store and the artifacts")
    ap.add_argument("--host", default="127.0.0.1", help="address to bind (default: loopback only)")
    ap.add_argument("--port", type=int, default=5000)
    args = ap.parse_args(argv)
    Path(args.root).mkdir(parents=True, exist_ok=True)
    cmd = command(args.root, args.host, args.port)
    print(f"MLflow server on http://{args.host}:{args.port} (store {Path(args.root).resolve()}); jobs log with\n"
          f"  MLFLOW_TRACKING_URI=http://{args.host}:{args.port}", flush=True)
    os.execv(cmd[0], cmd)


if __name__ == "__main__":
    main()
