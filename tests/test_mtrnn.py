"""The MTRNN with PB: its equation, PB wiring, phases, checkpoints, and PB self-organisation."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import torch
import torch.nn as nn

from tba.artifacts import ArtifactError
from tba.model import cells, checkpoint, fit, recognition
from tba.model import pb as pb_analysis
from tba.model.mtrnn import MTRNN, Sizes, connectivity, prediction_loss

TINY = Sizes(io=2, joints=1, fast=1, slow=1, pb=1, tau_io=2.0, tau_fast=5.0, tau_slow=70.0)


def sizes(io: int, fast: int, slow: int, pb: int, tau_slow: float = 70.0) -> Sizes:
    return Sizes(io=io, joints=min(3, io - 1), fast=fast, slow=slow, pb=pb, tau_io=2.0, tau_fast=5.0, tau_slow=tau_slow)


def sig(x):
    return 1.0 / (1.0 + np.exp(-x))


def test_forward_follows_the_leaky_integrator_equation_by_hand():
    model = MTRNN(TINY)
    n = TINY.n
    with torch.no_grad():
        model.W.copy_(torch.arange(1, n * n + 1, dtype=torch.float32).reshape(n, n) / 10 - 0.8)
        model.b.copy_(torch.tensor([0.1, -0.2, 0.3, 0.05]))
        model.V.copy_(torch.tensor([[0.5], [-0.5], [1.0], [2.0]]))
    teacher = torch.tensor([[[0.2, 0.7], [0.4, 0.1], [0.9, 0.3]]])  # (B=1, T=3, io=2)
    cs0, pbv, a = torch.tensor([[0.6]]), torch.tensor([[0.3]]), 0.25
    out = model(teacher, cs0, pbv, a).detach().numpy()[0]

    W = (model.W * model.mask).detach().numpy()
    mask = connectivity(TINY).numpy()
    assert mask[0, 3] == 0 and mask[3, 0] == 0 and mask[2, 3] == 1  # IO and Cs not connected
    b, V = model.b.detach().numpy(), model.V.detach().numpy()
    tau = np.array([2.0, 2.0, 5.0, 70.0])
    u = np.array([0.0, 0.0, 0.0, 0.6])  # u(0): Cs(0) learnt, the rest at rest
    y = sig(u)
    y_io = teacher[0, 0].numpy()
    expected = []
    for t in range(2):  # two steps by hand
        x_io = (1 - a) * teacher[0, t].numpy() + a * y_io
        x = np.concatenate([x_io, y[2:]])
        u = (1 - 1 / tau) * u + (1 / tau) * (W @ x + V @ [0.3] + b)
        y = sig(u)
        y_io = y[:2]
        expected.append(y_io)
    assert np.allclose(out, np.array(expected), atol=1e-6)


def test_residual_feature_units_predict_their_change_and_leave_the_joints_logistic():
    import dataclasses

    plain = MTRNN(TINY)
    res = MTRNN(dataclasses.replace(TINY, residual=True))
    res.load_state_dict(plain.state_dict())
    teacher = torch.tensor([[[0.2, 0.7], [0.4, 0.1], [0.9, 0.3], [0.5, 0.5]]])  # (1, 4, io=2): feature, joint
    cs0, pbv = torch.tensor([[0.6]]), torch.tensor([[0.3]])
    with torch.no_grad():
        y, r = plain(teacher, cs0, pbv, 0.0), res(teacher, cs0, pbv, 0.0)
    # teacher forced, both read the same inputs: the joint unit is unchanged and the feature
    # unit adds sigma(u) - 1/2 to the value it read
    assert torch.allclose(r[..., 1], y[..., 1])
    assert torch.allclose(r[0, :, 0], teacher[0, :3, 0] + y[0, :, 0] - 0.5, atol=1e-6)
    assert not torch.allclose(r[..., 0], y[..., 0])
    # with no drive the feature unit holds its value: an untrained model predicts that nothing moves
    with torch.no_grad():
        res.W.zero_()
        res.b.zero_()
    held = res(teacher, cs0, pbv, 1.0)
    assert torch.allclose(held[0, :, 0], torch.full((3,), 0.2)) and torch.allclose(held[0, :, 1], torch.full((3,), 0.5))


def test_displacement_units_predict_their_change_since_the_first_frame_and_hold_it_without_drive():
    plain = MTRNN(TINY)
    disp = MTRNN(dataclasses.replace(TINY, displacement=True))
    disp.load_state_dict(plain.state_dict())
    teacher = torch.tensor([[[0.2, 0.7], [0.4, 0.1], [0.9, 0.3], [0.5, 0.5]]])  # (1, 4, io=2): feature, joint
    cs0, pbv = torch.tensor([[0.6]]), torch.tensor([[0.3]])
    with torch.no_grad():
        y, d = plain(teacher, cs0, pbv, 0.0), disp(teacher, cs0, pbv, 0.0)
    # teacher forced, both read the same inputs: the feature unit adds sigma(u) - 1/2 to the
    # first frame's value (not to the value it read, as a residual unit would); the joint is unchanged
    assert torch.allclose(d[0, :, 0], 0.2 + y[0, :, 0] - 0.5, atol=1e-6) and torch.allclose(d[..., 1], y[..., 1])
    with torch.no_grad():
        disp.W.zero_()
        disp.b.zero_()
    assert torch.allclose(disp(teacher, cs0, pbv, 1.0)[0, :, 0], torch.full((3,), 0.2))  # no drive: it stays put


def test_a_start_input_body_reads_its_first_frame_at_every_step_through_u(tmp_path):
    gen = torch.Generator().manual_seed(0)
    base = sizes(4, 6, 3, 2)
    model = MTRNN(base, gen)
    start = MTRNN(dataclasses.replace(base, start_input=True))
    assert torch.equal(start.U, torch.zeros(base.n, 4))  # inert at first, as V
    start.load_state_dict({**model.state_dict(), "U": torch.randn(base.n, 4, generator=gen)})
    teacher = torch.rand(3, 8, 4, generator=gen)
    cs0, pbv = torch.randn(3, 3, generator=gen), torch.zeros(3, 2)
    # U x(0) is a per-sequence constant drive: the same as a bias of b + U x(0) in each sequence
    for i in range(3):
        alone = MTRNN(base)
        alone.load_state_dict(model.state_dict())
        with torch.no_grad():
            alone.b.add_(start.U @ teacher[i, 0])
            assert torch.allclose(start(teacher, cs0, pbv, 1.0)[i], alone(teacher[i:i + 1], cs0[i:i + 1], pbv[:1], 1.0)[0],
                                  atol=1e-6)
    assert any(p is start.U for p in start.body_parameters())  # trained with W, b; frozen with them for PB
    back = MTRNN(dataclasses.replace(base, start_input=True))
    checkpoint.load(checkpoint.save(tmp_path / "u.npz", start, {}, {}), back)
    assert torch.equal(back.U, start.U)


def test_with_zero_pb_weights_pb_has_no_effect_and_gradients_reach_cs0_and_pb():
    gen = torch.Generator().manual_seed(0)
    model = MTRNN(sizes(4, 6, 3, 2), gen)
    teacher = torch.rand(3, 8, 4, generator=gen)
    cs0 = torch.zeros(3, 3, requires_grad=True)
    with torch.no_grad():
        a = model(teacher, cs0, torch.zeros(3, 2), 0.5)
        b = model(teacher, cs0, torch.randn(3, 2, generator=gen) * 5, 0.5)
    assert torch.equal(a, b)
    with torch.no_grad():
        model.V.normal_(generator=gen)
    pbv = torch.zeros(3, 2, requires_grad=True)
    prediction_loss(model(teacher, cs0, pbv, 0.5), teacher).backward()
    assert cs0.grad.abs().sum() > 0 and pbv.grad.abs().sum() > 0
    assert torch.all(cs0.grad.abs().sum(1) > 0)  # every sequence's own Cs(0) gets a gradient


def _two_tool_sequences(n_per: int = 12, T: int = 20, shuffled: bool = False):
    """Sequences of two 'tools': the same motions, the second tool shifting the 'image' part.
    `shuffled`: the shift falls on a random half of the sequences, whatever their label, so
    the labels name no consistent tool effect."""
    gen = torch.Generator().manual_seed(1)
    t = torch.linspace(0, 1, T)
    phase = torch.rand(n_per, 1, generator=gen) * 6
    base = 0.5 + 0.3 * torch.sin(phase + 4 * t)  # (n, T)
    joints = torch.stack([base, 0.5 + 0.3 * torch.cos(phase + 4 * t)], -1)  # (n, T, 2)
    image = torch.stack([0.3 + 0.2 * base, 0.7 - 0.2 * base], -1).repeat(2, 1, 1)  # (2n, T, 2)
    shifted = torch.arange(2 * n_per) >= n_per  # the second tool: the same motion seen differently
    if shuffled:
        shifted = shifted[torch.randperm(2 * n_per, generator=gen)]
    seqs = torch.cat([image + 0.25 * shifted[:, None, None], joints.repeat(2, 1, 1)], -1)
    return seqs, np.array(["a"] * n_per + ["b"] * n_per)


def _fit_body_then_pb(seqs):
    """The two phases on a small net: the body (W, b, Cs(0)) on the first half's sequences, then
    V and every sequence's PB and Cs(0) on all of them, W and b frozen (`mtrnn.tools_cs0=learn`).
    -> (model, cs0, pb, W and b after phase 1)"""
    model = MTRNN(sizes(4, 12, 3, 2), torch.Generator().manual_seed(0))
    n = len(seqs)
    cs0 = torch.zeros(n // 2, 3)
    fit.fit(model, seqs[: n // 2], cs0, torch.zeros(n // 2, 2), [*model.body_parameters(), cs0], 0.3, fit.Schedule(300, 0.03))
    body = model.W.detach().clone(), model.b.detach().clone()
    with torch.no_grad():
        model.V.normal_(0.0, 0.1, generator=torch.Generator().manual_seed(0))
    cs0, pbv = torch.zeros(n, 3), torch.zeros(n, 2)
    fit.fit(model, seqs, cs0, pbv, [model.V, cs0, pbv], 0.3, fit.Schedule(400, 0.03))
    return model, cs0.detach(), pbv.detach(), body


def test_pb_separates_two_synthetic_tools_not_shuffled_ones_and_leaves_the_body_bit_identical():
    seqs, labels = _two_tool_sequences()
    model, cs0, pbv, (W, b) = _fit_body_then_pb(seqs)
    n = len(seqs)
    assert torch.equal(model.W, W) and torch.equal(model.b, b)
    score = pb_analysis.silhouette(pbv.numpy(), labels)
    assert score > 0.5, score
    # the same fit where the labels name no consistent effect: PB clusters by the shift, not the label
    *_, shuffled_pb, _ = _fit_body_then_pb(_two_tool_sequences(shuffled=True)[0])
    assert abs(pb_analysis.silhouette(shuffled_pb.numpy(), labels)) < 0.1
    # what a silhouette hides: PB of one motion under the two tools lies far apart against
    # the spread over motions, and the error rises from per-sequence to per-tool to no PB
    motions = np.tile(np.arange(n // 2), 2)
    same, between = pb_analysis.motion_distances(pbv.numpy(), labels, motions)
    assert same > 0.5 * between, (same, between)
    per_tool = torch.stack([pbv[torch.from_numpy(labels == t)].mean(0) for t in labels])
    errors = [fit.mse(model, seqs, cs0, p, 0.3) for p in (pbv, per_tool, torch.zeros(n, 2))]
    assert errors[0] <= errors[1] * 1.05 and errors[1] < 0.5 * errors[2], errors


def test_checkpoints_round_trip_without_pickle_and_refuse_other_sizes(tmp_path):
    model = MTRNN(sizes(4, 6, 3, 2), torch.Generator().manual_seed(0))
    path = checkpoint.save(tmp_path / "m.npz", model, {"cs0": np.ones((2, 3), np.float32)}, {})
    with np.load(path, allow_pickle=False) as npz:
        assert {"W", "b", "V", "cs0"} <= set(npz.files)
    other = MTRNN(sizes(4, 6, 3, 2))
    arrays, _ = checkpoint.load(path, other)
    assert torch.equal(other.W, model.W) and np.array_equal(arrays["cs0"], np.ones((2, 3)))
    with pytest.raises(ArtifactError, match="fast: checkpoint 6, config 7"):
        checkpoint.load(path, MTRNN(sizes(4, 7, 3, 2)))


@pytest.mark.parametrize("cell", ["lstm", "gru"])
def test_a_gated_body_steps_as_torchs_own_cell_with_pb_in_its_bias(cell):
    # torch.nn.LSTMCell / GRUCell given W_x, W_h and the per-sequence drive V pb + b as their
    # input bias: the same hidden state, so the same IO outputs sigma(W_o h + b_o)
    s = dataclasses.replace(sizes(4, 6, 3, 2), cell=cell)
    model = cells.build(s, torch.Generator().manual_seed(0))
    with torch.no_grad():
        model.V.normal_(0, 0.5, generator=torch.Generator().manual_seed(1))
        model.b.normal_(0, 0.5, generator=torch.Generator().manual_seed(2))
    x, pbv = torch.rand(1, 6, 4, generator=torch.Generator().manual_seed(3)), torch.tensor([[0.4, -0.7]])
    out = model(x, torch.zeros(1, 3), pbv, 0.0)  # teacher-forced: step t reads x[:, t]
    ref = (nn.LSTMCell if cell == "lstm" else nn.GRUCell)(4, 6)
    with torch.no_grad():
        ref.weight_ih.copy_(model.W_x), ref.weight_hh.copy_(model.W_h)
        ref.bias_ih.copy_((pbv @ model.V.T + model.b)[0]), ref.bias_hh.zero_()
        h, c, want = torch.zeros(1, 6), torch.zeros(1, 6), []
        for t in range(5):
            h, c = ref(x[:, t], (h, c)) if cell == "lstm" else (ref(x[:, t], h), c)
            want.append(torch.sigmoid(h @ model.W_o.T + model.b_o))
    assert torch.allclose(out[0], torch.cat(want), atol=1e-6)
    assert s.ignores_cs0 and not torch.equal(out, model(x, torch.zeros(1, 3), torch.zeros(1, 2), 0.0))  # PB drives it


def test_a_gated_body_round_trips_through_a_checkpoint_and_refuses_the_other_cell(tmp_path):
    s = dataclasses.replace(sizes(4, 6, 3, 2), cell="lstm")
    model = cells.build(s, torch.Generator().manual_seed(0))
    path = checkpoint.save(tmp_path / "m.npz", model, {}, {})
    back = cells.build(s)
    checkpoint.load(path, back)
    assert all(torch.equal(a, b) for a, b in zip(model.parameters(), back.parameters()))
    assert cells.body_weights(model) == ("W_x", "W_h", "b", "W_o", "b_o")  # V, the PB weights, is not the body's
    with pytest.raises(ArtifactError, match="cell: checkpoint lstm, config gru"):
        checkpoint.load(path, cells.build(dataclasses.replace(s, cell="gru")))


def test_silhouette_matches_a_hand_computed_case():
    x = np.array([[0.0], [1.0], [10.0], [12.0]])
    labels = np.array(["a", "a", "b", "b"])
    # point 0: a = 1, b = mean(10, 12) = 11 -> 10/11; point 1: a=1, b=10 -> 9/10;
    # point 2: a = 2, b = mean(10, 9) = 9.5 -> 7.5/9.5; point 3: a = 2, b = 11.5 -> 9.5/11.5
    expected = np.mean([10 / 11, 9 / 10, 7.5 / 9.5, 9.5 / 11.5])
    assert pb_analysis.silhouette(x, labels) == pytest.approx(expected)


def test_sklearn_silhouette_and_pca_agree_with_direct_computations():
    rng = np.random.default_rng(0)
    x = np.vstack([rng.normal(0, 1, (20, 3)), rng.normal(4, 1, (15, 3))])
    labels = np.array(["a"] * 20 + ["b"] * 15)
    d = np.linalg.norm(x[:, None] - x[None], axis=-1)
    own = labels[:, None] == labels[None]
    a = (d * own).sum(1) / (own.sum(1) - 1)
    b = (d * ~own).sum(1) / (~own).sum(1)
    assert pb_analysis.silhouette(x, labels) == pytest.approx(np.mean((b - a) / np.maximum(a, b)))
    coords, comps, ratio = pb_analysis.pca(x)
    centred = x - x.mean(0)
    _, sv, vt = np.linalg.svd(centred, full_matrices=False)
    assert np.allclose(np.abs(comps), np.abs(vt[:2])) and np.allclose(ratio, sv[:2] ** 2 / (sv ** 2).sum())
    assert np.allclose(np.abs(coords), np.abs(centred @ vt[:2].T))


def test_the_closed_loop_reads_only_the_first_teacher_frame():
    gen = torch.Generator().manual_seed(0)
    model = MTRNN(sizes(4, 6, 3, 2), gen)
    teacher = torch.rand(3, 8, 4, generator=gen)
    other = teacher.clone()
    other[:, 1:] = torch.rand(3, 7, 4, generator=gen)  # a different future
    cs0, pbv = torch.randn(3, 3, generator=gen), torch.randn(3, 2, generator=gen)
    with torch.no_grad():
        assert torch.equal(model(teacher, cs0, pbv, 1.0), model(other, cs0, pbv, 1.0))
        assert not torch.equal(model(teacher, cs0, pbv, 0.5), model(other, cs0, pbv, 0.5))
        # closed loop may run past the teacher; open loop may not
        assert model(teacher[:, :1], cs0, pbv, 1.0, steps=12).shape == (3, 12, 4)
    with pytest.raises(ValueError, match="only closed loop"):
        model(teacher[:, :2], cs0, pbv, 0.5, steps=5)


def test_shapes_that_would_broadcast_are_refused():
    model = MTRNN(sizes(4, 6, 3, 2))
    teacher = torch.rand(3, 8, 4)
    pred = model(teacher, torch.zeros(3, 3), torch.zeros(3, 2), 0.5)
    with pytest.raises(ValueError, match="need a teacher of shape"):
        prediction_loss(pred, teacher[:, :2])  # a 2-frame teacher against 7 predicted steps
    with pytest.raises(ValueError, match="need a teacher of shape"):
        prediction_loss(pred, teacher[:1])  # one sequence would broadcast over three
    with pytest.raises(ValueError, match="cs0"):
        model(teacher, torch.zeros(1, 3), torch.zeros(3, 2), 0.5)


def _planted(B: int = 16, T: int = 20):
    """Sequences generated closed loop by a random MTRNN from known PB and Cs(0)."""
    gen = torch.Generator().manual_seed(0)
    model = MTRNN(sizes(6, 12, 3, 2, tau_slow=8.0), gen)
    with torch.no_grad():
        model.W.mul_(4)
        model.V.normal_(0, 1.0, generator=gen)
        pb = torch.rand(B, 2, generator=gen) * 2 - 1
        cs0 = torch.randn(B, 3, generator=gen) * 2
        x0 = torch.rand(B, 1, 6, generator=gen)
        y = model(x0, cs0, pb, 1.0, steps=T - 1)
    return model, torch.cat([x0, y], 1), pb, cs0


def test_recognition_recovers_a_planted_pb_and_cs0_with_the_weights_fixed():
    model, data, pb, cs0 = _planted()
    W = model.W.detach().clone()
    r = recognition.recognise(model, data, 1500, 0.05, 0.5)
    assert torch.equal(model.W, W)
    assert (r.pb - pb).abs().mean() < 0.05 * pb.abs().mean()
    assert np.corrcoef(r.cs0.numpy().ravel(), cs0.numpy().ravel())[0, 1] > 0.95
    # a given Cs(0) stays as it is
    fixed = recognition.recognise(model, data, 50, 0.05, 0.5, cs0=cs0)
    assert torch.equal(fixed.cs0, cs0)


def test_prefix_recognition_never_sees_the_steps_it_is_scored_on():
    model, data, _, _ = _planted(B=6)
    other = data.clone()
    other[:, 6:] = torch.rand_like(other[:, 6:])  # change everything after a 5-step prefix
    score_a, ra = recognition.prefix_scores(model, data, 200, 0.05, 0.5, prefix=5)
    score_b, rb = recognition.prefix_scores(model, other, 200, 0.05, 0.5, prefix=5)
    assert torch.equal(ra.pb, rb.pb) and torch.equal(ra.cs0, rb.cs0)  # recognition read the prefix only
    assert score_b > 10 * score_a  # ... and the score is of the part it did not read


def test_short_training_prints_nothing_off_a_terminal_and_a_terminal_gets_a_bar(capsys, monkeypatch):
    from tba import progress

    model, data, _, _ = _planted(B=2)
    recognition.recognise(model, data, 20, 0.05, 0.5)  # seconds: under progress.QUIET_S
    out = capsys.readouterr()
    assert out.err == "" and out.out == ""  # pytest's streams are no terminal
    assert isinstance(progress.bar(10, "x"), progress.Lines)
    monkeypatch.setattr("sys.stderr.isatty", lambda: True, raising=False)
    assert not isinstance(progress.bar(10, "x"), progress.Lines)  # tqdm's bar


def test_pb_motion_distances_tell_tool_coding_from_motion_coding():
    rng = np.random.default_rng(0)
    motions = np.tile(np.arange(20), 2)
    tools = np.repeat(["a", "b"], 20)
    by_tool = np.where(tools[:, None] == "a", -1.0, 1.0) + rng.normal(0, 0.1, (40, 2))  # PB says the tool
    by_motion = rng.normal(size=(20, 2))[motions] + rng.normal(0, 0.1, (40, 2))  # PB says the motion
    same, between = pb_analysis.motion_distances(by_tool, tools, motions)
    assert same / between > 2
    same, between = pb_analysis.motion_distances(by_motion, tools, motions)
    assert same / between < 0.2


def test_noisy_teacher_forcing_corrupts_what_the_network_reads_and_scores_the_clean_teacher():
    gen = torch.Generator().manual_seed(0)
    model = MTRNN(sizes(4, 6, 3, 2), gen)
    teacher = torch.rand(5, 9, 4, generator=gen) * 0.8 + 0.1
    clean = teacher.clone()
    cs0, pbv = torch.zeros(5, 3), torch.zeros(5, 2)

    def one_update(**kw):
        seen = []  # (what the network read, what it predicted)
        hook = model.register_forward_hook(lambda _m, args, out: seen.append((args[0].detach(), out.detach())))
        curve = fit.fit(model, teacher, cs0, pbv, model.body_parameters(), 0.0,
                        fit.Schedule(epochs=1, lr=1e-3, report_every=1, **kw))
        hook.remove()
        return seen[0], curve[0]["loss"]

    (read, pred), loss = one_update(input_noise=0.1)
    assert torch.equal(teacher, clean)  # the data set itself is never corrupted
    noise = read - clean
    assert 0.08 < noise.std().item() < 0.12 and abs(noise.mean().item()) < 0.02
    # the loss is that of the corrupted input's predictions against the clean teacher
    assert loss == pytest.approx(prediction_loss(pred, clean).item(), rel=1e-6)
    assert loss != pytest.approx(prediction_loss(pred, read).item(), rel=1e-3)
    (read, _), _ = one_update()  # without noise the network reads the teacher as it is
    assert torch.equal(read, clean)


def test_a_body_with_zero_cs0_ignores_the_cs0_it_is_given_and_recognises_none():
    gen = torch.Generator().manual_seed(0)
    base = sizes(4, 6, 3, 2)
    model = MTRNN(base, gen)
    zero = MTRNN(dataclasses.replace(base, zero_cs0=True))
    zero.load_state_dict(model.state_dict())
    teacher = torch.rand(3, 8, 4, generator=gen)
    cs0, pbv = torch.randn(3, 3, generator=gen), torch.zeros(3, 2)
    with torch.no_grad():
        assert torch.equal(zero(teacher, cs0, pbv, 1.0), model(teacher, torch.zeros(3, 3), pbv, 1.0))
        assert not torch.equal(model(teacher, cs0, pbv, 1.0), model(teacher, torch.zeros(3, 3), pbv, 1.0))
    r = recognition.recognise(zero, teacher, 20, 0.05, 0.5, with_pb=False)
    assert torch.equal(r.cs0, torch.zeros(3, 3)) and r.curve == []  # nothing to fit


def test_a_body_with_a_cs0_encoder_starts_its_slow_context_at_the_encoded_first_frame(tmp_path):
    gen = torch.Generator().manual_seed(0)
    base = sizes(4, 6, 3, 2)
    model = MTRNN(base, gen)
    enc = MTRNN(dataclasses.replace(base, cs0_encoder=True))
    enc.load_state_dict({**model.state_dict(), "E": torch.randn(3, 4, generator=gen)})
    teacher = torch.rand(3, 8, 4, generator=gen)
    cs0, pbv = torch.randn(3, 3, generator=gen), torch.zeros(3, 2)
    with torch.no_grad():
        encoded = teacher[:, 0] @ enc.E.T  # u_s(0) = E x(0)
        assert torch.allclose(enc(teacher, cs0, pbv, 1.0), model(teacher, encoded, pbv, 1.0))
        assert torch.equal(enc(teacher, cs0, pbv, 1.0), enc(teacher, torch.zeros(3, 3), pbv, 1.0))  # cs0 ignored
    assert any(p is enc.E for p in enc.body_parameters())  # trained with W, b; frozen with them for PB
    r = recognition.recognise(enc, teacher, 20, 0.05, 0.5, with_pb=False)
    assert torch.equal(r.cs0, torch.zeros(3, 3)) and r.curve == []
    back = MTRNN(dataclasses.replace(base, cs0_encoder=True))
    checkpoint.load(checkpoint.save(tmp_path / "e.npz", enc, {}, {}), back)
    assert torch.equal(back.E, enc.E)


def test_the_object_map_recovers_a_planted_linear_readout():
    gen = torch.Generator().manual_seed(0)
    feats = torch.rand(400, 6, generator=gen)
    A = torch.randn(6, 2, generator=gen) * 10
    px = feats @ A + torch.tensor([16.0, 12.0])  # the object's pixels, a linear function plus its place
    assert torch.allclose(fit.object_map(feats, px), A, rtol=0.02)  # the ridge shrinks it by about 1 %
    # a unit that hardly varies gets no large coefficient for the noise it happens to explain
    still = torch.cat([feats, 1e-4 * torch.randn(400, 1, generator=gen)], 1)
    noisy_px = px + torch.randn(400, 2, generator=gen)
    assert fit.object_map(still, noisy_px)[-1].abs().max() < 1.0


def test_the_object_loss_trains_the_object_the_features_imply_closer_than_the_feature_loss_alone():
    gen = torch.Generator().manual_seed(0)
    # 5 features + 2 joints: each feature ramps from a random start at a rate the joints set
    joints = torch.rand(6, 1, 2, generator=gen)
    rate = 0.04 * (joints @ torch.rand(2, 5, generator=gen) - 0.5)  # (6, 1, 5)
    start = 0.3 + 0.4 * torch.rand(6, 1, 5, generator=gen)
    teacher = torch.cat([start + rate * torch.arange(10.0)[None, :, None], joints.expand(6, 10, 2)], -1)
    A = torch.zeros(5, 2)
    A[0, 0] = A[1, 1] = 30.0  # the object is the first two features, in px
    misses = {}
    for weight in (0.0, 0.1):
        s = Sizes(io=7, joints=2, fast=8, slow=3, pb=2, tau_io=1.0, tau_fast=1.0, tau_slow=70.0, residual=True)
        model = MTRNN(s, torch.Generator().manual_seed(1))
        cs0, pbv = torch.zeros(6, 3), torch.zeros(6, 2)
        fit.fit(model, teacher, cs0, pbv, model.body_parameters(), 0.0,
                fit.Schedule(epochs=150, lr=1e-2, object_map=A, object_weight=weight))
        with torch.no_grad():
            misses[weight] = fit.object_error(model(teacher, cs0, pbv, 0.0), teacher, A).item()
    assert misses[0.1] < 0.5 * misses[0.0], misses  # 0.007 against 0.022 px^2 when written
