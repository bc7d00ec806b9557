"""Plain text for reports: markdown tables, and the tracking store named without a machine path."""

from __future__ import annotations

from pathlib import Path

import pandas as pd


def md_table(df: pd.DataFrame) -> str:
    cols = list(df.columns)
    lines = ["| " + " | ".join(map(str, cols)) + " |", "|" + "---|" * len(cols)]
    lines += ["| " + " | ".join(str(v) for v in row) + " |" for row in df.itertuples(index=False)]
    return "\n".join(lines) + "\n"


def store_name(uri: str) -> str:
    """The tracking store as a reader elsewhere can name it: a file store by its file name
    (no machine path), a server by its address."""
    from urllib.parse import urlparse

    u = urlparse(uri)
    if u.scheme in ("http", "https"):
        return f"{u.scheme}://{u.netloc}"
    return f"{u.scheme + ':' if u.scheme else ''}{Path(u.path or uri).name}"
