"""Our optimizers give torch.optim's numbers to the last bit, so a model trained, recognised or
planned with them is the one torch.optim would give (mtrnn/optimizers.py)."""

import pytest
import torch

from mtrnn.optimizers import SGD, Adam, clip_grad_norm_

SHAPES = [(15, 28), (28, 28), (15,), (3, 2)]


def _params(seed: int) -> list[torch.nn.Parameter]:
    g = torch.Generator().manual_seed(seed)
    return [torch.nn.Parameter(torch.randn(s, generator=g)) for s in SHAPES]


def _grads(step: int, dead: int | None = None) -> list[torch.Tensor | None]:
    g = torch.Generator().manual_seed(100 + step)
    out = [torch.randn(s, generator=g) * 10 ** (step % 3 - 1) for s in SHAPES]
    if dead is not None:
        out[dead] = None
    return out


def _groups(ps):
    return [{"params": ps[:3]}, {"params": ps[3:], "lr": 0.05}]


def _run(opt, ps, steps: int, dead: int | None, zero_for_dead: bool, clip: str | None):
    for k in range(steps):
        for p, gr in zip(ps, _grads(k, dead), strict=True):
            p.grad = torch.zeros_like(p) if gr is None and zero_for_dead else gr
        if clip == "ours":
            clip_grad_norm_(ps, 3.0)
        elif clip == "torch":
            torch.nn.utils.clip_grad_norm_(ps, 3.0)
        opt.step()


@pytest.mark.parametrize("foreach", [True, False])
def test_adam_and_clip_match_torch_bit_for_bit(foreach):
    ours, ref = _params(0), _params(0)
    a = Adam(_groups(ours), lr=0.003, betas=(0.9, 0.99))
    b = torch.optim.Adam(_groups(ref), lr=0.003, betas=(0.9, 0.99), foreach=foreach)
    # our None gradient (a weight with an all-zero mask) against torch's zero gradient
    _run(a, ours, 12, dead=1, zero_for_dead=False, clip="ours")
    _run(b, ref, 12, dead=1, zero_for_dead=True, clip="torch")
    for p, r in zip(ours, ref, strict=True):
        assert torch.equal(p, r)
        for k in ("step", "exp_avg", "exp_avg_sq"):
            assert torch.equal(a.state[p][k], b.state[r][k]), k


def test_sgd_matches_torch_bit_for_bit():
    ours, ref = _params(1), _params(1)
    _run(SGD(_groups(ours), lr=0.2), ours, 5, None, False, None)
    _run(torch.optim.SGD(_groups(ref), lr=0.2), ref, 5, None, False, None)
    assert all(torch.equal(p, r) for p, r in zip(ours, ref, strict=True))


def test_clip_scales_to_the_norm_and_returns_the_norm_before():
    ps = _params(2)
    for p, gr in zip(ps, _grads(2), strict=True):
        p.grad = gr
    before = torch.linalg.vector_norm(torch.cat([p.grad.flatten() for p in ps]))
    total = clip_grad_norm_(ps, 1.0)
    after = torch.linalg.vector_norm(torch.cat([p.grad.flatten() for p in ps]))
    assert before > 1.0
    assert total == pytest.approx(before.item(), rel=1e-5)
    assert after == pytest.approx(1.0, rel=1e-5)


def test_restoring_a_state_that_does_not_fit_names_every_tensor():
    from mtrnn.checkpoint import CheckpointError
    from mtrnn.trainer import restore_optimizer

    ps = _params(3)
    opt = Adam(_groups(ps), lr=0.003)
    names = ["a", "b", "c", "d"]
    good = {f"optim.a.{k}": v for k, v in
            {"step": torch.tensor(3.0), "exp_avg": torch.zeros(SHAPES[0]),
             "exp_avg_sq": torch.zeros(SHAPES[0])}.items()}
    bad = {**good, "optim.b.step": torch.tensor(3.0), "optim.b.exp_avg": torch.zeros(2, 2),
           "optim.b.exp_avg_sq": torch.zeros(SHAPES[1]), "optim.c.exp_avg": torch.zeros(15)}
    with pytest.raises(CheckpointError, match=r"optim.b.exp_avg has shape \(2, 2\).*optim.c "):
        restore_optimizer(opt, names, bad)
    assert not opt.state                    # nothing half restored
    restore_optimizer(opt, names, good)
    assert opt.state[ps[0]]["step"] == 3 and ps[1] not in opt.state
