"""The body model's recurrent cell by name (mtrnn.cell): the paper's MTRNN, or a gated cell
with the same PB nodes and IO units (tba/model/gated.py). Every phase (body, tools, recognition,
planning) runs whichever is built here through the same `model(teacher, cs0, pb, feedback)`."""

from __future__ import annotations

import torch
import torch.nn as nn

from tba.model.gated import GATES, GatedPB
from tba.model.mtrnn import MTRNN, Sizes

CELLS = {"mtrnn": MTRNN, **{name: GatedPB for name in GATES}}


def build(sizes: Sizes, generator: torch.Generator | None = None) -> nn.Module:
    if sizes.cell not in CELLS:
        raise ValueError(f"mtrnn.cell={sizes.cell!r}: the cells are {', '.join(CELLS)}")
    return CELLS[sizes.cell](sizes, generator)


def body_weights(model: nn.Module) -> tuple[str, ...]:
    """The names of the body's own weights (not V, the PB weights): what the tools phase keeps
    frozen, or tunes and stores with mtrnn.tools_body=tuned."""
    body = model.body_parameters()
    return tuple(name for name, p in model.named_parameters() if any(p is q for q in body))
