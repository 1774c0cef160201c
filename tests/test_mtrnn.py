"""MTRNN: the numba pass in float32 and float64, its lanes and shards; structure and masks;
training reduces the loss; divergence is caught."""

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import torch

from mtrnn import backends
from mtrnn.model import MTRNN, MTRNNConfig
from mtrnn.trainer import LoopConfig, OptimConfig, TrainingDiverged

ROOT = Path(__file__).resolve().parent.parent


def small(**kw):
    cfg = MTRNNConfig(io_groups=[5, 3, 4], n_fast=6, n_slow=5, init_scale=0.5, **kw)
    m = MTRNN(cfg, n_actions=3).double()
    g = torch.Generator().manual_seed(0)   # not the global RNG: other tests draw from that
    with torch.no_grad():
        m.b_c.normal_(generator=g)
        m.b_o.normal_(generator=g)
    return m


def codes(m, B, T, seed=0):
    g = torch.Generator().manual_seed(seed)
    x = torch.rand(B, T, m.n_io, generator=g, dtype=torch.float64)
    return torch.cat([x[..., a:b] / x[..., a:b].sum(-1, keepdim=True) for a, b in m.bounds], -1)


def test_float32_pass_matches_float64():
    """Training runs in float32, where the compiled loops use their own exp polynomial and
    clipped sigmoid inputs (`mtrnn.kernels`): its loss, MSE and gradients stay those of the
    float64 pass (libm's exp) to float32 precision, with a -100 mode unit in the batch."""
    m = small(tau_io=2.0)
    B, T = 4, 12
    q = codes(m, B, T, seed=5)
    mask = torch.ones_like(q)
    mask[:, 0] = 0
    actions, mode = torch.tensor([0, 1, 2, 1]), torch.tensor([1.0, -1.0, 1.0, -1.0])
    with torch.no_grad():
        m.W_cc.mul_(4.0)                 # potentials well past the exp polynomial's small range
    ref = backends.loss_and_grads(m, q, mask, actions, mode, 0.7)
    m32 = MTRNN(m.cfg, 3).float()
    m32.load_state_dict({k: v.float() for k, v in m.state_dict().items()})
    got = backends.loss_and_grads(m32, q.float(), mask.float(), actions, mode.float(), 0.7)
    assert got[0] == pytest.approx(ref[0], rel=1e-5)
    assert got[1] == pytest.approx(ref[1], rel=1e-4)
    for n, g in ref[2].items():
        torch.testing.assert_close(got[2][n].double(), g, rtol=1e-4,
                                   atol=1e-5 * float(g.abs().max()), msg=n)


def test_lanes_give_the_one_lane_numbers():
    """The rows stepped on 1, 2 or 3 threads at once (`mtrnn.bptt.lane_cuts`) give the same
    gradients: bit for bit on OpenBLAS's SkylakeX kernels (the ones measured: the model does
    not depend on the lanes), to float32 precision elsewhere. 19 rows: lanes of 8, 8 and 3."""
    from threadpoolctl import threadpool_info

    from mtrnn import bptt

    m32 = MTRNN(small().cfg, 3).float()
    B, T = 19, 10
    q = codes(m32, B, T, seed=7).float()
    mask = torch.ones_like(q)
    mask[:, 0] = 0
    actions = torch.arange(B) % 3
    mode = torch.where(torch.arange(B) % 2 == 0, 1.0, -1.0)
    w, d = bptt.net(m32), bptt.data(q, mask, actions, mode)
    assert bptt.lane_cuts(B, 3) == [0, 8, 16, 19]
    exact = all(i.get("architecture") == "SkylakeX" for i in threadpool_info()
                if i.get("internal_api") == "openblas")
    one = bptt.run(w, d, 0.7, lanes=1)
    for lanes in (2, 3):
        got = bptt.run(w, d, 0.7, lanes=lanes)
        # float32 sums: one part in 1e9 on the measured kernels, float32 precision elsewhere
        assert got.sq_err == pytest.approx(one.sq_err, rel=1e-9 if exact else 1e-6)
        for n, g in one.grads.items():
            if exact:
                assert np.array_equal(got.grads[n], g), n
            else:
                np.testing.assert_allclose(got.grads[n], g, rtol=1e-5, atol=1e-7, err_msg=n)


def test_shards_add_up_to_the_batch_and_do_not_depend_on_processes():
    """A run's numbers depend on the shard split only: the same shards computed here or in two
    forked workers give the same bits (also after the weights change between epochs), and the
    split is still the batch's gradient (up to float sums)."""
    from mtrnn.shards import ShardedBPTT

    m = small()
    B, T = 5, 8
    q = codes(m, B, T, seed=3)
    mask = torch.ones_like(q)
    mask[:, 0] = 0
    actions, mode = torch.tensor([0, 1, 2, 1, 0]), torch.tensor([1.0, -1.0, 1.0, -1.0, 1.0])
    whole = backends.loss_and_grads(m, q, mask, actions, mode, 0.7)
    with ShardedBPTT(m, q, mask, actions, mode, 2, processes=1) as here, \
            ShardedBPTT(m, q, mask, actions, mode, 2, processes=2) as forked:
        for _ in range(2):
            a, b = here(0.7), forked(0.7)
            assert (a[0], a[1]) == (b[0], b[1])
            assert all(torch.equal(a[2][n], b[2][n]) for n in a[2])
            with torch.no_grad():
                m.W_cc.mul_(1.1)
    assert a[0] != whole[0]                      # the weights did change
    with ShardedBPTT(m, q, mask, actions, mode, 3, processes=2) as three:
        c = three(0.7)
    d = backends.loss_and_grads(m, q, mask, actions, mode, 0.7)
    assert c[0] == pytest.approx(d[0], rel=1e-12) and c[1] == pytest.approx(d[1], rel=1e-12)
    for n in d[2]:
        torch.testing.assert_close(c[2][n], d[2][n], rtol=1e-10, atol=1e-12, msg=n)


def test_a_failing_shard_worker_is_one_clear_error():
    from mtrnn.shards import ShardedBPTT

    class Faulty(ShardedBPTT):            # fault injection: the forked worker's shard raises
        def _run(self, w, j, open_ratio, epoch):
            if j == 1:
                raise FloatingPointError("shard 1 went wrong")
            return super()._run(w, j, open_ratio, epoch)

    m = small()
    q = codes(m, 4, 6)
    mask = torch.ones_like(q)
    actions, mode = torch.tensor([0, 1, 2, 1]), torch.ones(4, dtype=torch.float64)
    with Faulty(m, q, mask, actions, mode, 2, processes=2) as sharded:
        with pytest.raises(RuntimeError, match=r"(?s)BPTT worker failed.*shard 1 went wrong"):
            sharded(0.7)
    assert not sharded.workers


def test_structure_follows_the_paper():
    m = MTRNN(MTRNNConfig(), n_actions=3)
    assert m.n_io == 280 and m.n_ctx == 150
    assert m.IS.shape == (3, 2)
    # no IO <-> slow links, no IO -> IO links by default
    assert m.m_in[100:].sum() == 0 and m.m_out[:, 100:].sum() == 0 and m.m_oo.sum() == 0
    u0 = m.initial_potential(m.IS[[0, 0]].detach(), torch.tensor([1.0, -1.0]))
    assert u0[0, m.mode_idx].tolist() == [100.0, 100.0]
    assert u0[1, m.mode_idx].tolist() == [-100.0, -100.0]
    assert torch.equal(u0[0, m.is_idx], u0[1, m.is_idx])  # shared across modes
    state = m.init_state(m.IS[[0]].detach(), torch.tensor([1.0]))
    for _ in range(5):
        state, y = m.step(state, torch.full((1, 280), 1 / 100, dtype=torch.float64))
    assert state["u_c"][0, m.mode_idx].tolist() == [100.0, 100.0]   # clamped
    for a, b in m.bounds:
        torch.testing.assert_close(y[0, a:b].sum(), torch.tensor(1.0, dtype=y.dtype))


def test_bad_config_is_refused():
    with pytest.raises(ValueError, match="tau_fast must be >= 1"):
        MTRNN(MTRNNConfig(tau_fast=0.5), 1)
    with pytest.raises(ValueError, match="connection"):
        MTRNN(MTRNNConfig(connections=[["io", "brain"]]), 1)


def _fake_brain(m):
    class B:
        model = m
        dtype = torch.float64
    return B()


def _batch(m, B=3, T=12):
    from mtrnn.data import Batch
    q = codes(m, B, T, seed=3)
    mask = torch.ones_like(q)
    mask[:, 0] = 0
    return Batch(q=q, mask=mask, actions=torch.tensor([0, 1, 2]),
                 mode=torch.ones(B, dtype=torch.float64), lengths=torch.full((B,), T), names=[])


def test_training_reduces_loss_and_divergence_is_caught():
    from mtrnn.trainer import train_loop

    m = small()
    h = train_loop(_fake_brain(m), _batch(m), OptimConfig(lr=0.01), LoopConfig(epochs=150,
                                                                              open_ratio=1.0))
    assert h["loss"][-1] < 0.5 * h["loss"][0]
    m = small()
    with pytest.raises(TrainingDiverged, match="lower optim.lr"):
        train_loop(_fake_brain(m), _batch(m), OptimConfig(name="sgd", lr=1e3, clip=0,
                                                          diverge_factor=2.0),
                   LoopConfig(epochs=50, open_ratio=1.0))
    m = small()
    bad = _batch(m)
    bad.q[1, 4, 2] = float("nan")
    with pytest.raises(TrainingDiverged, match="epoch 0: loss nan"):
        train_loop(_fake_brain(m), bad, OptimConfig(), LoopConfig(epochs=5, open_ratio=1.0))


def test_frozen_connections_and_biases_stay_and_the_rest_learns():
    """`optim.frozen` / `frozen_biases` (here the primitives: IO <-> fast and fast -> fast
    with the IO and fast biases): those entries come out of training bit for bit as they went
    in, also under Adam moments that would move them, while the slow context's weights, the
    slow -> fast ones and the IS learn; the masks cover exactly the blocks named."""
    from mtrnn.trainer import make_optimizer, optim_params, optimizer_tensors, train_loop

    frozen = [["io", "fast"], ["fast", "io"], ["fast", "fast"]]
    m = small()
    nf, masks = m.cfg.n_fast, m.block_masks(frozen, ["io", "fast"])
    assert set(masks) == {"W_in", "W_cc", "W_out", "b_c", "b_o"}
    assert masks["W_in"][:nf].all() and not masks["W_in"][nf:].any()
    assert masks["W_cc"][:nf, :nf].all() and masks["W_cc"].sum() == nf * nf
    assert masks["W_out"][:, :nf].all() and not masks["W_out"][:, nf:].any()
    assert masks["b_c"].sum() == nf and masks["b_o"].all()
    before = {n: p.detach().clone() for n, p in m.named_parameters()}
    # Adam moments of a run that trained everything: a zero gradient alone would still step
    moments = small()
    opt = make_optimizer(optim_params(moments), OptimConfig(lr=0.01))
    for p in moments.parameters():
        p.grad = torch.ones_like(p)
    opt.step()
    tensors = optimizer_tensors(opt, [n for n, _ in optim_params(moments)])
    h = train_loop(_fake_brain(m), _batch(m), OptimConfig(lr=0.01, frozen=frozen,
                                                          frozen_biases=["io", "fast"]),
                   LoopConfig(epochs=40, open_ratio=0.7), opt_tensors=tensors)
    assert h["loss"][-1] < h["loss"][0]
    for n, mask in masks.items():
        assert torch.equal(getattr(m, n).detach()[mask], before[n][mask]), n
    learnt = [("W_cc", (slice(nf, None), slice(None))),          # into the slow context
              ("W_cc", (slice(None, nf), slice(nf, None))),      # slow -> fast
              ("b_c", slice(nf, None)), ("IS", slice(None))]
    for n, index in learnt:
        assert (getattr(m, n).detach()[index] != before[n][index]).any(), n
    with pytest.raises(KeyError):
        small().block_masks([["io", "brain"]])


def test_the_open_ratio_schedule_goes_linearly_to_its_final_share_and_is_used():
    """`loop.open_ratio_final` (scheduled sampling): open_ratio at the first epoch, the final
    share at the last, linear between; a schedule that stays put trains bit for bit as no
    schedule, and one that moves trains otherwise."""
    from mtrnn.trainer import open_ratio_at, train_loop

    sched = LoopConfig(epochs=5, open_ratio=1.0, open_ratio_final=0.0)
    assert [open_ratio_at(sched, e) for e in range(5)] == [1.0, 0.75, 0.5, 0.25, 0.0]
    assert open_ratio_at(LoopConfig(epochs=5, open_ratio=0.7), 3) == 0.7

    def losses(loop):
        m = small()
        return train_loop(_fake_brain(m), _batch(m), OptimConfig(lr=0.01), loop)["loss"]

    plain = losses(LoopConfig(epochs=20, open_ratio=0.7))
    assert losses(LoopConfig(epochs=20, open_ratio=0.7, open_ratio_final=0.7)) == plain
    moved = losses(LoopConfig(epochs=20, open_ratio=0.7, open_ratio_final=0.2))
    assert moved[0] == plain[0] and moved[-1] != plain[-1]


def test_blas_one_thread_holds_numbas_blas_too():
    """numba's gemm calls SciPy's OpenBLAS, a library of its own that loads on first use:
    `blas_one_thread` must hold it to one thread as well (else `threads=1` runs still use
    every core in it, and two of them side by side crawl). A fresh process, so the library
    is not loaded before the block."""
    code = ("from threadpoolctl import threadpool_info\n"
            "from mtrnn.threads import blas_one_thread\n"
            "with blas_one_thread():\n"
            "    import scipy.linalg.cython_blas\n"
            "    print(max(i['num_threads'] for i in threadpool_info() "
            "if i['user_api'] == 'blas'))\n")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                       cwd=ROOT, timeout=120)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == "1"


def test_input_noise_perturbs_the_p_and_vd_codes_of_the_input_only():
    """`loop.input_noise` (`mtrnn.data.with_input_noise`): each variant re-encodes noisy P and
    Vd readings, so those codes differ from the batch's and from each other while Vv's, the
    padding and the targets stay as they were; the same seed gives the same variants, and
    noise on P alone leaves the Vd codes clean and P's as with both."""
    from mtrnn.brain import TPMConfig
    from mtrnn.data import MODALITIES, make_batch, with_input_noise
    from mtrnn.trainer import fit_tpms
    from robots.demos import load_demos

    demos = load_demos(ROOT / "data" / "demos", actions=("RK", "UL"))[:3]
    maps = fit_tpms(demos, TPMConfig())
    b = make_batch(demos, maps, ["RK", "UL"])
    noisy = with_input_noise(b, demos, maps, 0.005, 4, seed=0)
    assert noisy.q is b.q and noisy.inputs.shape == (4, *b.q.shape)
    nP, nVd = (maps[k].size for k in MODALITIES[:2])
    i, d = 0, demos[0]
    real = slice(0, d.steps)
    P, Vd, Vv = (slice(0, nP), slice(nP, nP + nVd), slice(nP + nVd, None))
    x = noisy.inputs[:, i, real]
    for part in (P, Vd):
        assert (x[..., part] - b.q[i, real, part]).abs().max() > 1e-3
        assert (x[0, :, part] - x[1, :, part]).abs().max() > 1e-3
    torch.testing.assert_close(x[..., Vv], b.q[i, real, Vv].expand_as(x[..., Vv]),
                               rtol=0, atol=0)
    assert bool((noisy.inputs[:, i, d.steps:] == 0).all()) or d.steps == b.q.shape[1]
    torch.testing.assert_close(with_input_noise(b, demos, maps, 0.005, 4, seed=0).inputs,
                               noisy.inputs, rtol=0, atol=0)
    with pytest.raises(ValueError, match="not the batch's"):
        with_input_noise(b, demos[::-1], maps, 0.005, 4, seed=0)
    only_p = with_input_noise(b, demos, maps, 0.005, 4, seed=0, on=("P",)).inputs
    torch.testing.assert_close(only_p[..., P], noisy.inputs[..., P], rtol=0, atol=0)
    torch.testing.assert_close(only_p[..., Vd], b.q[..., Vd].expand_as(only_p[..., Vd]),
                               rtol=0, atol=0)
    with pytest.raises(ValueError, match=r"no noise on \['Vv'\]"):
        with_input_noise(b, demos, maps, 0.005, 4, seed=0, on=("Vv",))


def test_the_training_loop_cycles_the_input_variants_epoch_by_epoch():
    from dataclasses import replace

    from mtrnn.trainer import train_loop

    def losses(variants):
        m = small()
        b = _batch(m)
        return train_loop(_fake_brain(m), replace(b, inputs=torch.stack(variants)),
                          OptimConfig(lr=0.01), LoopConfig(epochs=4, open_ratio=0.7))["loss"]

    m = small()
    a, c = codes(m, 3, 12, seed=7), codes(m, 3, 12, seed=8)
    same, cycled = losses([a, a]), losses([a, c])
    assert cycled[0] == same[0] and cycled[1] != same[1]      # epoch 1 takes the second
    assert losses([a, c]) == cycled
