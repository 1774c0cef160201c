"""The numba backend: the MTRNN's CPU fast path (see `mtrnn.backends`).

The training pass is `mtrnn.bptt` (forward and the backward of Arie et al. 2011 Eq 8-10 written
out, its time steps compiled in `mtrnn.kernels`, a batch split over processes by
`mtrnn.shards`); the IS gradient of planning and recognition is the same backward written in
torch ops. Both are several times faster than autograd on this small network unrolled over
~140 steps (`bench/bench_mtrnn.py`), and `tests/test_backends.py` checks both against the torch
backend.
"""

from __future__ import annotations

import torch

from mtrnn.shards import ShardedBPTT

name = "numba"


def training_pass(model, q, mask, actions, mode, shards: int = 1, inputs=None) -> ShardedBPTT:
    """`mtrnn.shards.ShardedBPTT` over the batch (see `mtrnn.backends`)."""
    return ShardedBPTT(model, q, mask, actions, mode, shards, inputs=inputs)


@torch.no_grad()
def is_grad(model, is_values: torch.Tensor, mode: torch.Tensor, x0: torch.Tensor,
                        steps: int, loss_fn) -> tuple[torch.Tensor, torch.Tensor, dict]:
    """Closed-loop imagery from IS rows (B, n_is) and the gradient of a loss on it with
    respect to those rows only (weights frozen; Arie et al. 2011 Sec 2.2.5, Eq 9-10).

    `loss_fn(y_o)` gets the imagery (T, B, N) and returns (loss (B,), dE/dy_o (T, B, N)).
    The backward pass is written out in torch ops on the CPU (several times faster than
    autograd on this small, long-unrolled network). Returns (loss (B,), dE/dIS (B, n_is),
    history {"y_o": (B, T, N), "y_c": (B, T, C)})."""
    dt = x0.dtype
    B, N, C, T = x0.shape[0], model.n_io, model.n_ctx, steps
    W_in, W_cc, W_out, W_oo = model.masked_weights()
    use_oo = model.has_oo
    lam_c, kap_c = (1 - 1 / model.tau_c).clone(), (1 / model.tau_c).clone()
    lam_c[model.mode_idx], kap_c[model.mode_idx] = 1.0, 0.0
    lam_o, kap_o = 1 - 1 / model.cfg.tau_io, 1 / model.cfg.tau_io
    Wk_cc, Wk_in, bk_c = kap_c[:, None] * W_cc, kap_c[:, None] * W_in, kap_c * model.b_c
    WkT_cc, WkT_in, WT_out = Wk_cc.T.contiguous(), Wk_in.T.contiguous(), W_out.T.contiguous()
    u_c = torch.empty(T, B, C, dtype=dt)
    y_c = torch.empty(T, B, C, dtype=dt)
    u_o = torch.zeros(T, B, N, dtype=dt)
    y_o = torch.empty(T, B, N, dtype=dt)
    u_c[0] = model.initial_potential(is_values.to(dt), mode.to(dt))
    torch.sigmoid(u_c[0], out=y_c[0])
    y_o[0] = x0
    for t in range(T - 1):
        a = torch.addcmul(bk_c, lam_c, u_c[t]).addmm_(y_c[t], WkT_cc).addmm_(y_o[t], WkT_in)
        u_c[t + 1] = a
        torch.sigmoid(a, out=y_c[t + 1])
        ao = torch.addmm(model.b_o, y_c[t], WT_out)
        if use_oo:
            ao.addmm_(y_o[t], W_oo.T)
        u_o[t + 1] = ao if lam_o == 0 else lam_o * u_o[t] + kap_o * ao
        y_o[t + 1] = model.softmax_groups(u_o[t + 1])
    loss, dy_o = loss_fn(y_o)
    dy = y_c * (1 - y_c)
    g_c_next = torch.zeros(B, C, dtype=dt)
    g_o_next = torch.zeros(B, N, dtype=dt)
    for t in range(T - 1, -1, -1):
        if t < T - 1:
            da_o = kap_o * g_o_next
            g_c = torch.addmm(da_o @ W_out, g_c_next, Wk_cc).mul_(dy[t])
            g_c.addcmul_(lam_c, g_c_next)
            g_c[:, model.mode_idx] = 0.0
        else:
            g_c = g_c_next
        if t == 0:
            break
        v = dy_o[t].clone()                                   # dE/dy_o(t), then its input use
        if t < T - 1:
            v.addmm_(g_c_next, Wk_in)
            if use_oo:
                v.addmm_(da_o, W_oo)
        yv = y_o[t] * v
        g_o = yv - y_o[t] * torch.cat(
            [yv[:, a_:b_].sum(-1, keepdim=True).expand(-1, b_ - a_) for a_, b_ in model.bounds],
            -1)
        if lam_o != 0:
            g_o += lam_o * g_o_next
        g_c_next, g_o_next = g_c, g_o
    return loss, g_c[:, model.is_idx], {"y_o": y_o.transpose(0, 1), "y_c": y_c.transpose(0, 1)}
