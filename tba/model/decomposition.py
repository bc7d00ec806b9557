"""What PB is asked to explain (docs/method.md, "PB"): a body's error on the tools' sequences,
split into the part common to a tool, the part common to a motion across tools, and the rest.

PB (one vector per sequence) can carry a tool only where the body's error has a part that
every sequence of that tool shares. On the complete tool x motion grid of residuals r[t, k]
(each motion babbled once with every tool; a residual is a sequence's prediction error on
its image features, every step), the two-way split of analysis of variance:

    r[t, k] = m + a_t + b_k + e_tk      m = mean over t, k;  a_t = mean_k r[t, k] - m;
                                        b_k = mean_t r[t, k] - m;  e = the rest

is orthogonal, so the shares of sum |r|^2 add up to 1:
    mean K M |m|^2,  tool M sum_t |a_t|^2,  motion K sum_k |b_k|^2,  rest sum |e_tk|^2.
The tool share is what PB has to learn as a tool effect; the motion share is what the
shared Cs(0) of a motion can absorb; the rest is each sequence's own, which per-sequence PB
absorbs too, at the cost of clustering by tool. Per tool, the share of its error its own
mean error carries (|m + a_t|^2 M against sum_k |r[t, k]|^2).

Beside each share its chance level, what errors with no structure at all give (independent
noise on K tools x M motions): tool (K - 1) / KM, motion (M - 1) / KM, rest (K - 1)(M - 1) / KM;
with three tools a third of pure noise is "common to a motion"."""

from __future__ import annotations

import numpy as np

PARTS = ("mean", "tool", "motion", "rest")


def grid(residual: np.ndarray, tool: np.ndarray, motion: np.ndarray) -> tuple[np.ndarray, list, np.ndarray]:
    """(K, M, D) residuals of the motions every tool has, once each, from rows residual (N, ...)
    with their tool (N,) and motion (N,); the tools in order of appearance, the motions kept."""
    tools = list(dict.fromkeys(tool.tolist()))
    flat = residual.reshape(len(residual), -1)
    per = [{int(k): i for i, k in enumerate(motion) if tool[i] == t} for t in tools]
    kept = np.array(sorted(set.intersection(*(set(p) for p in per))), np.int64)
    r = np.stack([flat[[p[int(k)] for k in kept]] for p in per]) if len(kept) else np.zeros((len(tools), 0, flat.shape[1]))
    return r, tools, kept


def shares(residual: np.ndarray, tool: np.ndarray, motion: np.ndarray) -> dict[str, float]:
    """{mean, tool, motion, rest}_share of the residuals' energy on the complete grid and each
    one's _chance level, the
    mean squared residual (`mse`), the motions on the grid (`motions`) and per tool
    `tool_share.<tool>`; {} when fewer than two tools or two motions make the grid."""
    r, tools, kept = grid(residual, tool, motion)
    K, M = r.shape[:2]
    if K < 2 or M < 2:
        return {}
    m = r.mean((0, 1))  # (D,)
    a = r.mean(1) - m  # (K, D) tool effects
    b = r.mean(0) - m  # (M, D) motion effects
    e = r - m - a[:, None] - b[None]  # (K, M, D)
    total = float((r ** 2).sum())
    ss = {"mean": K * M * float((m ** 2).sum()), "tool": M * float((a ** 2).sum()),
          "motion": K * float((b ** 2).sum()), "rest": float((e ** 2).sum())}
    out = {f"{p}_share": ss[p] / total for p in PARTS}
    chance = {"mean": 1, "tool": K - 1, "motion": M - 1, "rest": (K - 1) * (M - 1)}
    out.update({f"{p}_share_chance": chance[p] / (K * M) for p in PARTS})
    out.update(mse=float((r ** 2).mean()), motions=float(M))
    for i, t in enumerate(tools):  # the tool's own mean error against all of its error
        out[f"tool_share.{t}"] = M * float(((m + a[i]) ** 2).sum()) / float((r[i] ** 2).sum())
    return out
