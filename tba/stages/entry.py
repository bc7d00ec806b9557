"""A stage's cache entry and its MLflow run: what a stage's compute and load are handed as `st`.

tba/pipeline.py opens one per stage run (`opened`: the entry locked, the run FAILED if the
stage raises) and publishes it; a stage's compute writes into it (`st.output(folder, name)`,
`st.save_metrics`, `st.main` last). Everything a stage shows is stored in the entry
(`outputs/<artifact folder>/<file>`, `metrics.json`), so a cache hit logs the same metrics,
figures and recordings to its new run without recomputing anything.
"""

from __future__ import annotations

import json
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Iterator, Optional

from tba import artifacts, cache, tracking
from tba.artifacts import ArtifactError


@dataclass
class Entry:
    name: str
    key: str
    dir: Path  # the cache entry
    main: Path  # written last: the entry is complete once it exists
    hit: bool
    run: Optional[tracking.StageRun]
    metrics: dict = field(default_factory=dict)
    result_key: str = ""  # the key results built on this one depend on (features: its extractor's), set by the runner

    @property
    def run_id(self) -> Optional[str]:
        """The stage's MLflow run; None for a result loaded from the cache without one."""
        return self.run.run_id if self.run is not None else None

    @property
    def outputs(self) -> Path:
        """Files logged as MLflow artifacts: outputs/<artifact folder>/<file>."""
        return self.dir / "outputs"

    def output(self, folder: str, name: str) -> Path:
        (self.outputs / folder).mkdir(parents=True, exist_ok=True)
        return self.outputs / folder / name

    def save_metrics(self, metrics: dict[str, float]) -> None:
        self._replace_metrics({k: float(v) for k, v in metrics.items()})
        artifacts.write_text(self.dir / "metrics.json", json.dumps(self.metrics, indent=1, sort_keys=True))

    def load_metrics(self) -> dict[str, float]:
        try:
            self._replace_metrics(json.loads((self.dir / "metrics.json").read_text()))
        except (OSError, ValueError) as err:
            raise ArtifactError(f"cache entry {self.dir} lacks a readable metrics.json ({err}): "
                                f"delete the folder and rerun to regenerate it") from err
        return self.metrics

    def _replace_metrics(self, metrics: dict) -> None:
        # in place: a result made from this entry before its metrics were read holds the same dict
        self.metrics.clear()
        self.metrics.update(metrics)

    def publish(self, patterns: tuple[str, ...] = (), tools: set[str] = frozenset()) -> None:
        """Log the entry's metrics and every output file of it to this stage's run: as MLflow
        metrics those of the stage's HEADLINE `patterns` that `tracking.headline` keeps, all of
        them in the run's metrics table."""
        if not self.metrics:
            self.load_metrics()
        tracking.log_metrics(self.run, tracking.headline(self.metrics, patterns, tools))
        tracking.log_table(self.run, self.metrics)
        if self.outputs.is_dir():
            for folder in sorted(p for p in self.outputs.iterdir() if p.is_dir()):
                for f in sorted(folder.iterdir()):
                    if f.is_file() and not f.name.startswith("."):
                        tracking.log_artifact(self.run, f, folder.name)


@contextmanager
def opened(cfg, name: str, key: str, main: str, tool: Optional[str] = None, run_name: Optional[str] = None,
          parent: Optional[str] = None) -> Iterator[Entry]:
    """Find the entry of (stage, key), lock it, and open the stage's MLflow run (FAILED if it
    raises). Under the lock no other writer is alive, so leftover temporaries are stale."""
    entry = cache.entry(cfg.paths.cache, name, key)
    with cache.lock(entry):
        hit = (entry / main).exists()
        with tracking.stage_run(cfg, name, key, tool=tool, run_name=run_name, parent=parent, entry=entry) as sr:
            if not hit:
                artifacts.remove_stale_temporaries(entry, recursive=True)
                # a line when work starts, so a log shows which stage is busy (its progress follows)
                print(f"{name}: computing{f' ({tool})' if tool else ''}, not in the cache ({name}/{key})", flush=True)
            tracking.set_tag(sr, "tba.cache_hit", str(hit).lower())
            yield Entry(name, key, entry, entry / main, hit, sr)


def summary(st: Entry, headline: str, items: dict[str, object]) -> str:
    """The lines a stage prints when it ends: what it made and where everything went."""
    lines = [f"{headline}{' (cache hit)' if st.hit else ''}"]
    lines += [f"  {label:<10} {value}" for label, value in items.items()]
    lines.append(f"  {'MLflow':<10} {tracking.describe(st.run)}")
    return "\n".join(lines)
