"""Figure helpers shared by the stages: image grids and atomically saved PNGs."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from tba import artifacts


def grid(tiles: np.ndarray, zoom: int = 4, gap: int = 2, background: int = 128) -> np.ndarray:
    """uint8 tiles (rows, cols, H, W) -> one (rows*(H*zoom+gap)-gap, cols*(W*zoom+gap)-gap) image,
    each tile enlarged `zoom` times by pixel repetition (the images are only 32x24)."""
    rows, cols, h, w = tiles.shape
    sheet = np.full((rows * (h * zoom + gap) - gap, cols * (w * zoom + gap) - gap), background, np.uint8)
    for r in range(rows):
        for c in range(cols):
            y, x = r * (h * zoom + gap), c * (w * zoom + gap)
            sheet[y:y + h * zoom, x:x + w * zoom] = np.kron(tiles[r, c], np.ones((zoom, zoom), np.uint8))
    return sheet


def labelled_grid(path: Path, tiles: np.ndarray, rows: list[str], cols: list[str], title: str = "",
                  zoom: int = 4) -> Path:
    """uint8 tiles (rows, cols, H, W) saved as one PNG figure with each row and column named
    (what a tile shows, and when or which): a grid a reader can read without its caption."""
    r, c, h, w = tiles.shape
    if (len(rows), len(cols)) != (r, c):
        raise ValueError(f"a {r} x {c} grid needs {r} row and {c} column labels, got {len(rows)} and {len(cols)}")
    plt = pyplot()
    sheet = grid(tiles, zoom)
    fig, ax = plt.subplots(figsize=(1.6 + sheet.shape[1] / 72, 0.6 + sheet.shape[0] / 72 + 0.3 * bool(title)))
    ax.imshow(sheet, cmap="gray", vmin=0, vmax=255, interpolation="nearest")
    ax.set_yticks([(i + 0.5) * (h * zoom + 2) - 1 for i in range(r)], rows, fontsize=7)
    ax.set_xticks([(j + 0.5) * (w * zoom + 2) - 1 for j in range(c)], cols, fontsize=7, rotation=0)
    ax.tick_params(length=0)
    ax.grid(False)  # a plot's theme (seaborn_theme) may be set: no grid lines over the images
    ax.xaxis.tick_top()
    for side in ax.spines.values():
        side.set_visible(False)
    if title:
        ax.set_title(title, fontsize=8, pad=14)
    fig.tight_layout()
    return save_figure(path, fig)


def to_uint8(images: np.ndarray) -> np.ndarray:
    """Images in [0, 1] -> uint8."""
    return (np.clip(images, 0.0, 1.0) * 255).round().astype(np.uint8)


def save_png(path: Path, image: np.ndarray) -> Path:
    from PIL import Image

    return artifacts.atomic_write(path, lambda f: Image.fromarray(image).save(f, format="PNG"))


def save_figure(path: Path, fig) -> Path:
    """Save a matplotlib figure atomically and close it."""
    import matplotlib.pyplot as plt

    artifacts.atomic_write(path, lambda f: fig.savefig(f, format="png", dpi=100))
    plt.close(fig)
    return path


def pyplot():
    """matplotlib.pyplot on the file-only Agg backend (no display here or in CI)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def learning_curve(path: Path, panels: list[tuple[list, list, str]], ylabel: str, title: str = "") -> Path:
    """One log-scale panel per (x values, y values, x label), side by side, saved as PNG."""
    seaborn_theme()
    plt = pyplot()
    fig, axes = plt.subplots(1, len(panels), figsize=(4.5 * len(panels), 3.2), squeeze=False)
    for ax, (x, y, xlabel) in zip(axes[0], panels):
        ax.plot(x, y, marker="." if len(x) < 100 else None)
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabel)
        ax.set_yscale("log")
        ax.grid(alpha=0.3)
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    return save_figure(path, fig)


def seaborn_theme():
    """seaborn with the one style every figure of the project shares (a report's and a run's)."""
    pyplot()  # the non-interactive backend first
    import seaborn as sns

    sns.set_theme(style="whitegrid", context="paper")
    return sns
