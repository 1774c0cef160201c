"""The backend contract (`mtrnn.backends`): the numba fast path and the torch reference
(autograd through `MTRNN.step`) give the same loss, MSE and gradients on the same model and
batch, for the training pass and for the IS gradient of planning and recognition; CUDA runs
where a GPU exists. Tolerances: float64 rel 1e-7 (the two sum in different orders), float32
rel 1e-4 (the numba loops use their own exp polynomial)."""

import pytest
import torch

from mtrnn import backends
from mtrnn.backends import numba_backend, torch_backend
from mtrnn.model import MTRNN, MTRNNConfig

EXTRA = [([], 1.0, 1.0), ([], 1.0, 0.6), ([], 2.0, 0.6),
         ([["io", "io"], ["io", "slow"], ["slow", "io"]], 2.0, 0.7),
         ([["io", "io"], ["slow", "io"]], 2.0, 1.0)]


def small(extra=(), tau_io=1.0, dtype=torch.float64):
    cfg = MTRNNConfig(io_groups=[5, 3, 4], n_fast=6, n_slow=5, init_scale=0.5, tau_io=tau_io)
    cfg.connections += list(extra)
    m = MTRNN(cfg, n_actions=3).double()
    g = torch.Generator().manual_seed(0)   # not the global RNG: other tests draw from that
    with torch.no_grad():
        m.b_c.normal_(generator=g)
        m.b_o.normal_(generator=g)
    return m.to(dtype)


def batch(m, B=4, T=9, seed=0):
    g = torch.Generator().manual_seed(seed)
    x = torch.rand(B, T, m.n_io, generator=g, dtype=torch.float64)
    q = torch.cat([x[..., a:b] / x[..., a:b].sum(-1, keepdim=True) for a, b in m.bounds], -1)
    mask = torch.ones_like(q)
    mask[:, 0] = 0
    mask[1, :, :5] = 0        # a demonstrator sequence: no P target
    mask[2, 6:] = 0           # a shorter, padded sequence
    actions = torch.arange(B) % 3
    mode = torch.where(torch.arange(B) % 2 == 0, 1.0, -1.0).double()
    dt = next(m.parameters()).dtype
    return q.to(dt), mask.to(dt), actions, mode.to(dt)


def both(m, data, ratio):
    with numba_backend.training_pass(m, *data) as a, torch_backend.training_pass(m, *data) as b:
        return a(ratio), b(ratio)


@pytest.mark.parametrize("extra,tau_io,ratio", EXTRA)
def test_training_pass_is_the_same_on_both_backends(extra, tau_io, ratio):
    m = small(extra, tau_io)
    (la, ma, ga), (lb, mb, gb) = both(m, batch(m), ratio)
    assert la == pytest.approx(lb, rel=1e-10)
    assert ma == pytest.approx(mb, rel=1e-10)
    assert set(ga) == set(gb) == {n for n, _ in m.named_parameters()}
    for n in ga:
        torch.testing.assert_close(ga[n], gb[n], rtol=1e-7, atol=1e-10, msg=n)


@pytest.mark.parametrize("shards", [1, 2])
def test_noisy_inputs_are_the_input_and_the_clean_codes_the_target_on_both_backends(shards):
    """With input variants (`mtrnn.data.with_input_noise`) the epoch picks the input and the
    loss is still against the clean q, on both backends (and in two shards)."""
    m = small([], 2.0)
    q, mask, actions, mode = batch(m)
    noisy = torch.stack([batch(m, seed=s)[0] for s in (1, 2, 3)])
    args = (m, q, mask, actions, mode)
    with numba_backend.training_pass(*args, shards=shards, inputs=noisy) as a, \
            torch_backend.training_pass(*args, inputs=noisy) as b, \
            torch_backend.training_pass(m, noisy[1], mask, actions, mode) as clean_in:
        for epoch in (0, 4):          # variant 0, then 4 % 3 = 1
            (la, ma, ga), (lb, mb, gb) = a(0.7, epoch), b(0.7, epoch)
            assert la == pytest.approx(lb, rel=1e-10) and ma == pytest.approx(mb, rel=1e-10)
            for n in ga:
                torch.testing.assert_close(ga[n], gb[n], rtol=1e-7, atol=1e-10, msg=n)
        # variant 1 as the input but q as the target: not the loss of training on variant 1
        assert lb != pytest.approx(clean_in(0.7)[0], rel=1e-5)
        assert b(0.7, 0)[0] != pytest.approx(lb, rel=1e-5)     # the epochs' inputs differ


def test_training_pass_is_the_same_on_both_backends_in_float32():
    m = small([], 2.0, torch.float32)
    with torch.no_grad():
        m.W_cc.mul_(4.0)            # potentials past the exp polynomial's small range
    (la, ma, ga), (lb, mb, gb) = both(m, batch(m, B=5, T=12, seed=5), 0.7)
    assert la == pytest.approx(lb, rel=1e-5)
    assert ma == pytest.approx(mb, rel=1e-4)
    for n in ga:
        assert ga[n].dtype == gb[n].dtype == torch.float32
        torch.testing.assert_close(ga[n], gb[n], rtol=1e-4, atol=1e-5 * float(gb[n].abs().max()),
                                   msg=n)


@pytest.mark.parametrize("extra,tau_io", [([], 1.0), ([["io", "io"], ["slow", "io"]], 2.0)])
def test_is_gradient_is_the_same_on_both_backends(extra, tau_io):
    m = small(extra, tau_io)
    B, T = 3, 8
    g = torch.Generator().manual_seed(1)
    x0 = torch.softmax(torch.randn(B, m.n_io, generator=g, dtype=torch.float64), -1)
    c = torch.randn(T, B, m.n_io, generator=g, dtype=torch.float64)
    z = torch.randn(B, 2, generator=g, dtype=torch.float64)
    mode = torch.tensor([1.0, -1.0, 1.0], dtype=torch.float64)

    def loss_fn(y):  # any smooth loss on the imagery, with its gradient
        return (c * y).sum((0, 2)) ** 2, 2 * (c * y).sum((0, 2))[None, :, None] * c

    la, ga, ha = numba_backend.is_grad(m, z, mode, x0, T, loss_fn)
    lb, gb, hb = torch_backend.is_grad(m, z, mode, x0, T, loss_fn)
    torch.testing.assert_close(la, lb)
    torch.testing.assert_close(ga, gb, rtol=1e-7, atol=1e-10)
    for k in ("y_o", "y_c"):
        torch.testing.assert_close(ha[k], hb[k])


def test_the_default_is_the_fastest_for_the_device_and_bad_choices_are_named():
    assert backends.resolve("auto", "cpu") == "numba"
    assert backends.resolve("auto", "cuda") == "torch"
    assert backends.resolve("torch", "cpu") == "torch"
    assert backends.get("auto", "cpu") is numba_backend
    with pytest.raises(ValueError, match="backend must be one of auto, torch, numba"):
        backends.get("jax")
    with pytest.raises(ValueError, match="numba backend runs on the CPU only"):
        backends.get("numba", "cuda")
    assert backends.backend_problems("backend", "jax", "cpu")
    assert backends.device_problems("device", "gpu0") == [
        "device 'gpu0' is not a torch device (cpu, cuda, cuda:1, mps, ...)"]
    if not torch.cuda.is_available():
        assert "no CUDA device" in backends.device_problems("device", "cuda")[0]
    with pytest.raises(ValueError, match="shards 1"):
        torch_backend.training_pass(small(), *batch(small()), shards=2)


@pytest.mark.skipif(not torch.cuda.is_available(), reason="no CUDA device")
@pytest.mark.parametrize("dtype", [torch.float64, torch.float32])
def test_the_torch_backend_on_cuda_gives_the_cpu_numbers(dtype):
    m = small([], 2.0, dtype)
    data = batch(m)
    with numba_backend.training_pass(m, *data) as run:
        ref = run(0.7)
    mc = small([], 2.0, dtype).to("cuda")
    with torch_backend.training_pass(mc, *[t.cuda() for t in data]) as run:
        got = run(0.7)
    rel = 1e-7 if dtype == torch.float64 else 1e-4
    assert got[0] == pytest.approx(ref[0], rel=rel)
    for n, g in ref[2].items():
        assert got[2][n].device.type == "cuda"
        torch.testing.assert_close(got[2][n].cpu(), g, rtol=rel * 10,
                                   atol=rel * float(g.abs().max()), msg=n)
