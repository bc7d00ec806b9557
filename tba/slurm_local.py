"""A one-node SLURM cluster on this machine, to try (and test) `hydra/launcher=slurm` against
the real scheduler: munge, slurmctld and slurmd as background daemons, one partition `tba`
holding this host with its real core and memory counts.

    python -m tba.slurm_local start     # idempotent: waits until `sinfo` shows the node idle
    python -m tba.slurm_local status
    python -m tba.slurm_local stop

Needs root and Debian's packages (`apt-get install -y slurm-wlm munge`). Everything it writes
lies under --root (default /tmp/tba-slurm): the slurm.conf (clients find it through
$SLURM_CONF, which `start` prints), spool and state folders, logs, and the job-completion
record (jobcomp/filetxt: one line per finished job with its JobState; `sacct` needs a
slurmdbd database, which a one-node demo does without).
"""

from __future__ import annotations

import argparse
import os
import shutil
import socket
import subprocess
import sys
import time
from pathlib import Path

NEEDED = ("munged", "slurmctld", "slurmd", "sbatch", "sinfo", "scontrol")
PACKAGES = "apt-get install -y slurm-wlm munge"
PARTITION = "tba"


class ClusterError(RuntimeError):
    pass


def check_installed() -> None:
    path = os.environ.get("PATH", "") + ":/usr/sbin:/sbin"  # the daemons live in sbin
    missing = [b for b in NEEDED if shutil.which(b, path=path) is None]
    if missing:
        raise ClusterError(f"SLURM is not installed here (no {', '.join(missing)}): install it with `{PACKAGES}`")
    if os.geteuid() != 0:
        raise ClusterError("a local SLURM cluster runs its daemons as root: run this as root")


def memory_mb() -> int:
    for line in Path("/proc/meminfo").read_text().splitlines():
        if line.startswith("MemTotal:"):
            return int(line.split()[1]) // 1024 * 9 // 10  # leave a tenth to the system
    raise ClusterError("cannot read MemTotal from /proc/meminfo")


def slurm_conf(root: Path) -> str:
    host = socket.gethostname().split(".")[0]
    return "\n".join([
        "# written by python -m tba.slurm_local: a one-node cluster on this machine",
        "ClusterName=tba", f"SlurmctldHost={host}", "SlurmUser=root", "SlurmdUser=root",
        "AuthType=auth/munge", "ProctrackType=proctrack/linuxproc", "TaskPlugin=task/none",
        "SelectType=select/cons_tres", "SelectTypeParameters=CR_Core_Memory",
        "SchedulerType=sched/backfill", "ReturnToService=2", "MpiDefault=none",
        f"StateSaveLocation={root / 'state'}", f"SlurmdSpoolDir={root / 'spool'}",
        f"SlurmctldPidFile={root / 'slurmctld.pid'}", f"SlurmdPidFile={root / 'slurmd.pid'}",
        f"SlurmctldLogFile={root / 'slurmctld.log'}", f"SlurmdLogFile={root / 'slurmd.log'}",
        "AccountingStorageType=accounting_storage/none", "JobAcctGatherType=jobacct_gather/none",
        "JobCompType=jobcomp/filetxt", f"JobCompLoc={root / 'jobcomp.log'}",
        "MinJobAge=600", "SlurmdTimeout=60", "KillWait=5",
        f"NodeName={host} CPUs={os.cpu_count()} RealMemory={memory_mb()} State=UNKNOWN",
        f"PartitionName={PARTITION} Nodes={host} Default=YES MaxTime=INFINITE State=UP", ""])


def env(root: Path) -> dict:
    return {**os.environ, "SLURM_CONF": str(root / "slurm.conf")}


def _alive(pidfile: Path) -> bool:
    try:
        os.kill(int(pidfile.read_text().strip()), 0)
        return True
    except (OSError, ValueError):
        return False


def node_state(root: Path) -> str:
    out = subprocess.run(["sinfo", "-h", "-p", PARTITION, "-o", "%T"], env=env(root), capture_output=True, text=True,
                         timeout=20)
    return out.stdout.strip() if out.returncode == 0 else ""


def start(root: Path, wait_s: float = 90.0) -> None:
    check_installed()
    for d in ("state", "spool"):
        (root / d).mkdir(parents=True, exist_ok=True)
    conf = root / "slurm.conf"
    conf.write_text(slurm_conf(root))
    munge_pid = Path("/run/munge/munged.pid")
    if not _alive(munge_pid):
        Path("/run/munge").mkdir(parents=True, exist_ok=True)
        shutil.chown("/run/munge", "munge", "munge")
        subprocess.run(["runuser", "-u", "munge", "--", "munged"], check=True)
    if not _alive(root / "slurmctld.pid"):
        subprocess.run(["slurmctld", "-f", str(conf)], check=True, env=env(root))
    if not _alive(root / "slurmd.pid"):
        subprocess.run(["slurmd", "-f", str(conf)], check=True, env=env(root))
    deadline = time.monotonic() + wait_s
    while time.monotonic() < deadline:
        if node_state(root) == "idle":
            return
        time.sleep(1.0)
    raise ClusterError(f"the node did not become idle within {wait_s:.0f} s (sinfo says {node_state(root)!r}); "
                       f"see {root / 'slurmctld.log'} and {root / 'slurmd.log'}")


def stop(root: Path) -> None:
    for name in ("slurmd", "slurmctld"):
        pidfile = root / f"{name}.pid"
        if _alive(pidfile):
            os.kill(int(pidfile.read_text().strip()), 15)
    deadline = time.monotonic() + 20
    while time.monotonic() < deadline and any(_alive(root / f"{n}.pid") for n in ("slurmd", "slurmctld")):
        time.sleep(0.5)


def job_states(root: Path) -> dict[str, str]:
    """JobId -> JobState of every finished job, from the job-completion record."""
    path = root / "jobcomp.log"
    out = {}
    if path.exists():
        for line in path.read_text().splitlines():
            fields = dict(f.split("=", 1) for f in line.split() if "=" in f)
            if "JobId" in fields:
                out[fields["JobId"]] = fields.get("JobState", "")
    return out


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("action", choices=("start", "stop", "status"))
    ap.add_argument("--root", default="/tmp/tba-slurm", help="where the config, state and logs live")
    args = ap.parse_args(argv)
    root = Path(args.root).resolve()
    try:
        if args.action == "start":
            start(root)
            print(f"one-node SLURM cluster up: partition {PARTITION}, {os.cpu_count()} CPUs, {memory_mb()} MB\n"
                  f"  export SLURM_CONF={root / 'slurm.conf'}")
        elif args.action == "stop":
            stop(root)
            print("stopped")
        else:
            check_installed()
            print(node_state(root) or "down")
    except ClusterError as err:
        print(f"tba.slurm_local: {err}", file=sys.stderr)
        sys.exit(2)


if __name__ == "__main__":
    main()
