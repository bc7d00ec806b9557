"""The paper's phases 2 and 3 on the tools' babbling (docs/method.md, "PB"): with W and b
frozen (or, mtrnn.tools_body=tuned, fine-tuned beside PB), learn the PB weights V and each
training sequence's PB (or, mtrnn.pb_per=tool, each trained tool's) and Cs(0) where
mtrnn.tools_cs0 says so; then, every weight fixed,
recognise the PB (and Cs(0)) of the trained tools' held-out sequences and of every sequence of
the unseen tools."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import torch

from tba.config import ConfigError, ToolsBody, ToolsCs0, ToolsPb
from tba.model import fit as fitting
from tba.model import cells, decomposition, fidelity, pb_space, recognition, teacher
from tba.model.mtrnn import MTRNN
from tba.sim.dataset import partition


@dataclass
class Fitted:
    x: torch.Tensor  # (N, T, io) every row's teacher sequence
    cs0: torch.Tensor  # (N, slow)
    pb: torch.Tensor  # (N, pb)
    tool: np.ndarray  # (N,) tool of each row
    seq: np.ndarray  # (N,) its babbling index (its motion)
    role: np.ndarray  # (N,) train | heldout | unseen
    plan: dict  # how rows get their Cs(0) (cs0_plan), as keyword arguments of the fits
    curve: list[dict]  # phase 2's training curve


def tool_names(cfg) -> tuple[list[str], list[str]]:
    trained = list(cfg.mtrnn.pb_tools)
    return trained, [t for t in cfg.mtrnn.recognize_tools if t not in trained]


def rows(cfg, data: dict) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(tool, seq, role) of every sequence the stage fits: trained tools' training then
    held-out sequences (of the one split, within the selection), then every selected
    sequence of each unseen tool, in the config's tool order."""
    trained, unseen = tool_names(cfg)
    tool, seq, role = [], [], []
    for t in trained:
        tr, he = partition(data[t].arrays, cfg.split, cfg.babble)
        for idx, r in ((tr, "train"), (he, "heldout")):
            tool += [t] * len(idx)
            seq += list(idx)
            role += [r] * len(idx)
    for t in unseen:
        tr, he = partition(data[t].arrays, cfg.split, cfg.babble)
        idx = np.union1d(tr, he)
        tool += [t] * len(idx)
        seq += list(idx)
        role += ["unseen"] * len(idx)
    return np.array(tool), np.array(seq, np.int64), np.array(role)


def cs0_plan(cfg, model: MTRNN, ex, data: dict, tool: np.ndarray, seq: np.ndarray, role: np.ndarray,
              x: torch.Tensor) -> dict:
    """How each row gets its Cs(0) under mtrnn.tools_cs0, as keyword arguments of the fits:
    shared: rows of one motion (the same babbling index: the same seed moves the arm alike
    with every tool) share one Cs(0); body: each row keeps the Cs(0) the frozen body recognises
    on the bare-hand sequence of its motion; learn: each row has its own."""
    m = cfg.mtrnn
    if m.tools_cs0 == ToolsCs0.shared:
        return {"motions": torch.from_numpy(seq)}
    if m.tools_cs0 == ToolsCs0.body:
        bare = data["bare"].arrays  # the tools' bare-hand set, from the features stage
        twins = np.unique(seq)
        r = recognition.recognise(model, teacher.make(ex, bare, twins), m.recognition_epochs, m.pb_lr,
                                  fitting.training_feedback(m, model.sizes),
                                  with_pb=False, label="tools: bare-hand twins' Cs(0)")
        return {"cs0": r.cs0[torch.from_numpy(np.searchsorted(twins, seq))]}
    return {}


def pick(kw: dict, sel: np.ndarray) -> dict:
    """The Cs(0) plan of the rows `sel`."""
    return {k: v[torch.from_numpy(sel)] for k, v in kw.items()}


def fit(cfg, model: MTRNN, ex, data: dict, bare_data: dict) -> Fitted:
    """Phase 2 (V, the training rows' PB and, unless given, their Cs(0); W and b frozen) and
    phase 3 (recognition of the other rows, every weight fixed) on the rows of `rows`."""
    m = cfg.mtrnn
    tool, seq, role = rows(cfg, data)
    if not (role == "train").any():
        raise ConfigError(f"babble.select={cfg.babble.select.value} leaves no training sequence of "
                          f"mtrnn.pb_tools={list(m.pb_tools)} to train PB on")
    x = torch.cat([teacher.make(ex, data[t].arrays, seq[tool == t]) for t in dict.fromkeys(tool)])  # (N, T, io)
    plan = cs0_plan(cfg, model, ex, bare_data, tool, seq, role, x)
    before = {k: getattr(model, k).detach().clone() for k in cells.body_weights(model)}
    with torch.no_grad():  # small random PB weights: zero V would give PB no gradient
        model.V.normal_(0.0, 0.1, generator=torch.Generator().manual_seed(m.seed))
    tr = role == "train"
    # phase 2: V, the training rows' PB and (unless given) their Cs(0)
    train_plan = pick(plan, tr)
    if "cs0" in train_plan:
        cs0_table, index = train_plan["cs0"].clone(), None
    elif "motions" in train_plan:
        ids, index = torch.unique(train_plan["motions"], return_inverse=True)
        cs0_table = torch.zeros(len(ids), model.sizes.slow)
    else:
        cs0_table, index = torch.zeros(int(tr.sum()), model.sizes.slow), None
    if m.pb_per == ToolsPb.tool:  # (K, pb) one PB per trained tool, its rows index it
        names, pb_index = np.unique(tool[tr], return_inverse=True)
        pb_train, pb_index = torch.zeros(len(names), model.sizes.pb), torch.from_numpy(pb_index)
    else:
        pb_train, pb_index = torch.zeros(int(tr.sum()), model.sizes.pb), None
    tuned = m.tools_body == ToolsBody.tuned
    fixed_cs0 = "cs0" in train_plan or model.sizes.ignores_cs0  # given, or ignored by the model
    curve = fitting.fit(model, x[tr], cs0_table, pb_train,
                        [model.V, pb_train] + ([] if fixed_cs0 else [cs0_table])
                        + (model.body_parameters() if tuned else []),
                        fitting.training_feedback(m, model.sizes),
                        fitting.Schedule(m.pb_epochs, m.pb_lr, body_lr=m.lr if tuned else None,
                                         weights=fitting.loss_weights(m, model.sizes), object_weight=m.object_weight,
                                         object_map=object_map(m, model, x[tr], data, tool[tr], seq[tr])),
                        cs0_index=index, pb_index=pb_index, label="tools: PB")
    cs0 = torch.zeros(len(x), model.sizes.slow)
    pbv = torch.zeros(len(x), model.sizes.pb)
    cs0[tr] = (cs0_table if index is None else cs0_table[index]).detach()
    pbv[tr] = (pb_train if pb_index is None else pb_train[pb_index]).detach()
    # phase 3: recognition, every weight fixed. Held-out sequences of the trained tools
    # share Cs(0) by motion among themselves (shared); an unseen tool's sequence takes its
    # motion's Cs(0) from the trained tools where they have one
    motion_cs0 = {int(k): c for k, c in zip(seq[tr], cs0[tr])}
    held = role == "heldout"
    groups = [(held, pick(plan, held))]
    if "motions" in plan:  # unseen: their motion's Cs(0) from the trained tools, else their own
        known = (role == "unseen") & np.isin(seq, list(motion_cs0) + list(seq[held]))
        groups += [(known, None), ((role == "unseen") & ~known, {})]
    else:
        groups += [(role == "unseen", pick(plan, role == "unseen"))]
    for sel, kw in groups:
        if not sel.any():
            continue
        if kw is None:
            kw = {"cs0": torch.stack([motion_cs0[int(k)] for k in seq[sel]])}
        r = recognition.recognise(model, x[sel], m.recognition_epochs, m.pb_lr,
                                  fitting.training_feedback(m, model.sizes), label="tools: recognition", **kw)
        cs0[sel], pbv[sel] = r.cs0, r.pb
        if sel is held:
            motion_cs0.update({int(k): c for k, c in zip(seq[sel], r.cs0)})
    for k, v in before.items():
        if not tuned and not torch.equal(v, getattr(model, k)):
            raise RuntimeError(f"the tools phase changed body weight {k}: it must stay frozen")
    return Fitted(x, cs0, pbv, tool, seq, role, plan, curve)


def scores(cfg, model: MTRNN, f: Fitted) -> dict[str, float]:
    """The fits' errors: open-loop on the training rows and on the recognised ones, closed loop
    on held-out rows after recognition from a prefix (the honest score), and the PB ablation."""
    m = cfg.mtrnn
    x, cs0, pbv, tool, role, plan = f.x, f.cs0, f.pb, f.tool, f.role, f.plan
    tr, held = role == "train", role == "heldout"
    metrics = {}
    metrics["train_mse"] = fitting.mse(model, x[tr], cs0[tr], pbv[tr], 0.0)
    for r_name in ("heldout", "unseen"):
        sel = torch.from_numpy(role == r_name)
        if sel.any():
            metrics[f"recognition_mse.{r_name}"] = fitting.mse(model, x[sel], cs0[sel], pbv[sel], 0.0)
    if held.any():
        # honest: PB (and Cs(0)) from a prefix, the rest closed loop
        metrics["heldout_mse"], _ = recognition.prefix_scores(
            model, x[held], m.recognition_epochs, m.pb_lr, fitting.training_feedback(m, model.sizes), m.prefix_steps,
            **pick(plan, held))
        metrics.update(ablation(cfg, model, x, plan, pbv, cs0, tool, role))
    return metrics


def ablation(cfg, model: MTRNN, x: torch.Tensor, plan: dict, pbv: torch.Tensor, cs0: torch.Tensor,
                tool: np.ndarray, role: np.ndarray) -> dict[str, float]:
    """Closed-loop error on the trained tools' held-out sequences with each sequence's own
    recognised PB, with its tool's mean training PB, and with no PB (Cs(0) recognised anew
    for each, PB fixed): PB that carries the tool makes these rise in that order."""
    m = cfg.mtrnn
    held = role == "heldout"
    out = {"heldout_mse.per_sequence_pb": fitting.mse(model, x[held], cs0[held], pbv[held], 1.0)}
    centroid = {t: pbv[(tool == t) & (role == "train")].mean(0) for t in dict.fromkeys(tool[held])}
    for name, fixed in (("per_tool_pb", torch.stack([centroid[t] for t in tool[held]])),
                        ("no_pb", torch.zeros(int(held.sum()), model.sizes.pb))):
        r = recognition.recognise(model, x[held], m.recognition_epochs, m.pb_lr, fitting.training_feedback(m, model.sizes),
                                  pb=fixed,
                                  label=f"tools: Cs(0) with {name}", **pick(plan, held))
        out[f"heldout_mse.{name}"] = fitting.mse(model, x[held], r.cs0, fixed, 1.0)
    return out


def new_tool_pb(cfg, model: MTRNN, ex, arrays: dict, name: str, seq: np.ndarray, cs0: np.ndarray,
                role: np.ndarray) -> np.ndarray:
    """(pb,) the PB of a tool the tools stage never saw (a user's own YAML tool): recognised,
    like an unseen tool's, on its babbling `arrays` with the training seed, every weight fixed,
    each sequence at the Cs(0) its motion has on the trained tools (rows seq, cs0, role of
    the tools result); their centroid, as an unseen tool's."""
    m = cfg.mtrnn
    motion_cs0 = {int(s): c for s, c, r in zip(seq, cs0, role) if r == "train"}
    seqs = np.array([s for s in range(len(arrays["joints"])) if s in motion_cs0], np.int64)
    if not len(seqs):
        raise ConfigError(f"tool '{name}' shares no babbling motion with the trained tools: its PB cannot be "
                          f"recognised with their Cs(0)")
    x = teacher.make(ex, arrays, seqs)
    fixed = torch.from_numpy(np.stack([motion_cs0[int(s)] for s in seqs]))
    r = recognition.recognise(model, x, m.recognition_epochs, m.pb_lr, fitting.training_feedback(m, model.sizes),
                              cs0=fixed, label=f"generate: PB of {name}")
    return r.pb.numpy().mean(0)


def feature_residuals(cfg, model: MTRNN, x: torch.Tensor, cs0: torch.Tensor, pb: torch.Tensor) -> np.ndarray:
    """(B, T - 1, F) the image-feature prediction errors of x (B, T, io) in the feedback PB is
    fitted with: what is left for PB to explain."""
    with torch.no_grad():
        pred = model(x, cs0, pb, fitting.training_feedback(cfg.mtrnn, model.sizes))
    return (pred - x[:, 1:])[..., :model.sizes.features].numpy()


def explained(cfg, body: MTRNN, model: MTRNN, f: Fitted) -> dict[str, float]:
    """residual.before.* and residual.after.* (logged under pb.): the split (tba/model/decomposition.py) of
    the trained tools' training sequences' feature errors, before PB (the body as the body
    stage left it, PB at zero, Cs(0) recognised as phase 2 shares it) and after (the fitted
    PB and Cs(0), on the weights phase 2 left)."""
    m = cfg.mtrnn
    tr = f.role == "train"
    zero = torch.zeros(int(tr.sum()), body.sizes.pb)
    kw = pick(f.plan, tr)
    cs0 = kw.pop("cs0") if "cs0" in kw else None
    r = recognition.recognise(body, f.x[tr], m.recognition_epochs, m.pb_lr, fitting.training_feedback(m, body.sizes),
                              pb=zero, cs0=cs0, label="tools: Cs(0) with no PB", **kw)
    out = {}
    for name, res in (("before", feature_residuals(cfg, body, f.x[tr], r.cs0, zero)),
                      ("after", feature_residuals(cfg, model, f.x[tr], f.cs0[tr], f.pb[tr]))):
        out.update({f"residual.{name}.{k}": v for k, v in decomposition.shares(res, f.tool[tr], f.seq[tr]).items()})
    return out


def object_map(m, model: MTRNN, x: torch.Tensor, data: dict, tool: np.ndarray, seq: np.ndarray):
    """The object loss's map (fitting.object_map) on the rows x (B, T, io) of tools `tool` and
    babbling sequences `seq`, or None when mtrnn.object_weight is 0."""
    if m.object_weight <= 0:
        return None
    xy = torch.cat([teacher.object_position(data[t].arrays, seq[tool == t]) for t in dict.fromkeys(tool)])  # as x
    F = model.sizes.features
    return fitting.object_map(x[..., :F].reshape(-1, F), xy.reshape(-1, 2))  # position in frame widths


def tool_pb(f: Fitted) -> torch.Tensor:
    """(N, pb) the PB each row's tool starts a plan from (tba/evaluation/known.py): a trained
    tool's training centroid, an unseen tool's recognised centroid."""
    out = torch.empty_like(f.pb)
    for t in dict.fromkeys(f.tool):
        out[torch.from_numpy(f.tool == t)] = f.pb[torch.from_numpy(pb_space.start_rows(f.tool, f.role, t))].mean(0)
    return out


def forward_fidelity(cfg, model: MTRNN, f: Fitted, data: dict, reader) -> dict[str, float]:
    """fidelity.* (logged under pb.): where the forward model, at its tool's PB, puts the object at the end of
    the trained tools' held-out sequences and of the unseen tools' (tba/model/fidelity.py), per
    role and per tool: the babbling's own check of the evaluation's fidelity link, on data no
    goal set shares."""
    rec = f.role != "train"
    px = np.stack([data[t].arrays["object_px"][s] for t, s in zip(f.tool[rec], f.seq[rec])])  # (B, T, 2)
    tool, role = f.tool[rec], f.role[rec]
    groups = {"heldout": role == "heldout", "unseen": role == "unseen", **{f"tool.{t}": tool == t for t in dict.fromkeys(tool)}}
    return fidelity.tool_fidelity(cfg, model, f.x[torch.from_numpy(rec)], tool_pb(f)[torch.from_numpy(rec)], groups,
                                  reader, px, cfg.mtrnn.recognition_epochs)
