"""Stage cache: results stored under a key derived from what produced them.

A key hashes the stage's name, its artifact format version, the config values that
determine its result and the keys of the upstream results it consumed. Settings that
change only how fast a result is made (worker counts, chunk sizes) stay out of the key,
so changing them is still a cache hit. An entry is the folder `ROOT/STAGE/KEY/`; it is
complete when its main file exists, which is written last and atomically.
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path
from typing import Iterable


def key(stage: str, version: int, payload: dict, upstream: Iterable[str] = ()) -> str:
    blob = json.dumps({"stage": stage, "version": version, "config": payload, "upstream": list(upstream)},
                      sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(blob.encode()).hexdigest()[:20]


def entry(root: str | Path, stage: str, cache_key: str) -> Path:
    return Path(root).expanduser().resolve() / stage / cache_key
