"""Progress bars (tqdm) for long loops: drawn on a terminal, silent in logs and in CI."""

from __future__ import annotations

import os
import sys

from tqdm.auto import tqdm


def enabled() -> bool:
    return sys.stderr.isatty() and not os.environ.get("CI")


def bar(total: int, desc: str, unit: str = "it"):
    """A tqdm bar over `total` steps; a no-op object when progress is not shown."""
    return tqdm(total=total, desc=desc, unit=unit, disable=not enabled(), leave=False, dynamic_ncols=True)
