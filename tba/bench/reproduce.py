"""Reproduction benchmark: one seed's stage CPU before and after a change, and 1 against 2 workers.

    python -m tba.bench.reproduce --before ebb48d2      # or: make bench (quick scale, seed 7)
    python -m tba.bench.reproduce --scale tiny           # no --before: this tree only

Prints, from one run on this machine, each measured side by side:
1. per stage, the CPU minutes of one seed's `make reproduce` (every experiment, cold cache,
   2 workers) of commit --before and of this tree, read from each report's stage_times.csv,
   and their ratio;
2. the wall time of this tree's reproduction on 1 and on 2 workers (their ratio, and the
   critical path each prints);
3. single-process episodes/s of executing a motion (tba.bench.babble's measure) under the
   --before commit's simulation code and this tree's.
The --before commit runs from a git worktree of this checkout; each reproduction gets its own
temporary store and cache, so nothing it computes is reused or kept. Time it with nothing else
running: the ratios are only as good as the machine is quiet.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pandas as pd

from tba.progress import clock

ROOT = Path(__file__).resolve().parents[2]

# run inside a tree's interpreter path, so the episodes are that commit's simulation code
EPISODES = """
import json, numpy as np
from tba.bench.babble import compose, episodes_per_s
from tba.sim import babble
cfg = compose("T")
points, _, starts = babble.plan(cfg)
idx = np.linspace(0, len(points) - 1, {n}).round().astype(int)
print(json.dumps(episodes_per_s(cfg, points[idx], starts[idx])))
"""


def run_in(tree: Path, args: list[str], cwd: Path, env: dict | None = None) -> subprocess.CompletedProcess:
    """`python args` with `tree`'s tba first on the path; refuses if another tba is imported."""
    env = {**os.environ, **(env or {}), "PYTHONPATH": str(tree)}
    where = subprocess.run([sys.executable, "-c", "import tba; print(tba.__file__)"], env=env, cwd=cwd,
                           capture_output=True, text=True, check=True).stdout.strip()
    if not Path(where).resolve().is_relative_to(tree.resolve()):
        raise SystemExit(f"[bench] {tree} imports tba from {where}: uninstall the other copy or run from {tree}")
    return subprocess.run([sys.executable, *args], env=env, cwd=cwd, capture_output=True, text=True,
                          stdin=subprocess.DEVNULL)


def reproduce(tree: Path, work: Path, seed: int, scale: str, workers: int) -> tuple[float, pd.DataFrame, str]:
    """(wall seconds, stage_times.csv, critical-path line) of one seed reproduced cold."""
    work.mkdir(parents=True)
    env = {"MLFLOW_TRACKING_URI": f"sqlite:///{work / 'mlflow.db'}", "TBA_CACHE_DIR": str(work / "cache")}
    start = time.perf_counter()
    out = run_in(tree, ["-m", "tba.reproduce", "--seeds", str(seed), "--name", "bench", "--workers", str(workers),
                        f"scale={scale}", f"report.root={work / 'reports'}", f"hydra.sweep.dir={work / 'multirun'}"],
                 cwd=work, env=env)
    wall = time.perf_counter() - start
    if out.returncode != 0:
        raise SystemExit(f"[bench] the reproduction in {tree} failed:\n{out.stdout[-2000:]}{out.stderr[-3000:]}")
    path = re.search(r"critical path (\S+)", out.stdout)
    return wall, pd.read_csv(work / "reports" / "bench" / "stage_times.csv"), path.group(1) if path else "-"


def cpu_minutes(times: pd.DataFrame) -> pd.Series:
    stages = times[times.stage != "job"]
    return stages.groupby("stage").cpu_seconds.sum() / 60


def episodes(tree: Path, work: Path, n: int) -> dict[str, float]:
    out = run_in(tree, ["-c", EPISODES.format(n=n)], cwd=work)
    if out.returncode != 0:
        raise SystemExit(f"[bench] timing episodes in {tree} failed:\n{out.stderr[-3000:]}")
    return json.loads(out.stdout.strip().splitlines()[-1])


def worktree(rev: str, where: Path) -> Path:
    """A checkout of `rev` beside this one (git worktree), for running its code."""
    if not (ROOT / ".git").exists():
        raise SystemExit(f"[bench] --before needs a git checkout of tba; {ROOT} is not one")
    try:
        subprocess.run(["git", "-C", str(ROOT), "worktree", "add", "--detach", "-q", str(where), rev], check=True,
                       capture_output=True, text=True)
    except subprocess.CalledProcessError as e:
        raise SystemExit(f"[bench] cannot check out --before {rev}: {e.stderr.strip()}") from None
    return where


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--before", help="the commit to compare with (a sha, tag or branch); none: this tree only")
    ap.add_argument("--seed", type=int, default=7, help="a seed the project reports nothing of")
    ap.add_argument("--scale", default="quick", help="the scale both reproductions run at")
    ap.add_argument("--episodes", type=int, default=10, help="motions for the episodes/s comparison")
    args = ap.parse_args()

    tmp = Path(tempfile.mkdtemp(prefix="tba-bench-"))
    trees = {"after": ROOT}
    try:
        if args.before:
            trees = {"before": worktree(args.before, tmp / "before-tree"), **trees}
        eps = {name: episodes(tree, tmp, args.episodes) for name, tree in trees.items()}
        runs = {}
        for name, tree in trees.items():
            runs[name, 2] = reproduce(tree, tmp / f"{name}-2", args.seed, args.scale, 2)
            print(f"[bench] {name}: seed {args.seed} at {args.scale} scale on 2 workers in {clock(runs[name, 2][0])}",
                  flush=True)
        runs["after", 1] = reproduce(ROOT, tmp / "after-1", args.seed, args.scale, 1)
    finally:
        if args.before:
            subprocess.run(["git", "-C", str(ROOT), "worktree", "remove", "--force", str(tmp / "before-tree")],
                           capture_output=True)
        shutil.rmtree(tmp, ignore_errors=True)

    label = {"before": f"before ({args.before})", "after": "after (this tree)"}
    table = pd.DataFrame({label[name]: cpu_minutes(runs[name, 2][1]) for name in trees})
    table.loc["total"] = table.sum()
    if args.before:
        table["after/before"] = table[label["after"]] / table[label["before"]]
    print(f"\nCPU minutes by stage, one seed ({args.seed}) reproduced cold at {args.scale} scale on 2 workers:")
    print(table.round(2).to_string())
    print("wall: " + ", ".join(f"{label[n]} {clock(runs[n, 2][0])}" for n in trees))
    w1, w2 = runs["after", 1], runs["after", 2]
    print(f"\n--workers 1 against --workers 2 (this tree): {clock(w1[0])} against {clock(w2[0])} = {w1[0] / w2[0]:.2f} x; "
          f"critical path {w1[2]} and {w2[2]}")
    print("\nexecuting a motion, single process, tool T at paper scale (episodes/s):")
    for render in ("all", "last", "none"):
        line = "  ".join(f"{label[n]} {eps[n][render]:6.1f}" for n in trees)
        ratio = f"  = {eps['after'][render] / eps['before'][render]:.2f} x" if args.before else ""
        print(f"  rendering {render:4s}  {line}{ratio}")


if __name__ == "__main__":
    main()
