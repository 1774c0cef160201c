"""The MTRNN's training pass: forward over a batch and the gradients of its KL loss by BPTT
(Arie et al. 2011 Eq 6, 8-10), hand-written on numpy arrays.

`MTRNN.bptt` and `mtrnn.shards.ShardedBPTT` call `run`; `MTRNN.step` is the same network for
generation and `tests/test_mtrnn.py` checks these gradients against autograd through it.

Why numpy and not torch: a step is ~25 small ops on (batch x 280) arrays and the time is their
per-call cost, not arithmetic; numpy's ufuncs cost about half of torch's per call here, and
`np.add.reduceat` does a softmax group's sums for all three groups in one call (measured: an
epoch at open_ratio 0.7 took 0.5-0.7x the time of the torch loop it replaced, in the same
process, on three occasions). BLAS runs on one thread (`blas_one_thread`): two threads made
these small products slower (an epoch 69-84 ms against 55).

The IO input is x(t) = r q(t) + (1 - r) y_o(t) with r = open_ratio (1: the paper's open loop).
For r = 1 the input projections, the outputs and their error terms do not depend on the
recurrence, so each is one product over all steps and only the context units are stepped.
"""

from __future__ import annotations

from contextlib import contextmanager
from dataclasses import dataclass

import numpy as np
import torch
from threadpoolctl import ThreadpoolController

EPS = 1e-12
_BLAS: list[ThreadpoolController] = []


@contextmanager
def blas_one_thread():
    # one controller per process: finding the BLAS libraries again costs ~1.5 ms an epoch
    if not _BLAS:
        _BLAS.append(ThreadpoolController())
    with _BLAS[0].limit(limits=1, user_api="blas"):
        yield


@dataclass
class Net:
    """The model's weights as the pass uses them (taken once per epoch by `net`): masked, the
    context time constants folded in (kap = 1/tau, lam = 1 - kap; the mode units keep their
    clamped potential through lam = 1, kap = 0), transposed where a product needs it, and cut
    to the first k context units where only those exchange with the IO layer."""
    k: int
    lam_c: np.ndarray
    kap_c: np.ndarray
    lam_o: float
    kap_o: float
    WkT_cc: np.ndarray    # (C, C): a_c += y_c @ WkT_cc
    WkT_in: np.ndarray    # (N, k): a_c[:, :k] += x @ WkT_in
    Wk_cc: np.ndarray     # (C, C) backward
    Wk_in: np.ndarray     # (k, N) backward
    bk_c: np.ndarray
    WT_out: np.ndarray    # (k, N): a_o = y_c[:, :k] @ WT_out + b_o
    W_out: np.ndarray     # (N, k) backward
    W_oo: np.ndarray | None
    b_o: np.ndarray
    u0: np.ndarray        # (B, C) initial potentials of the batch's rows (IS, mode)
    starts: np.ndarray    # softmax groups' first columns
    sizes: np.ndarray
    masks: dict[str, np.ndarray]
    is_idx: slice
    mode_idx: slice
    n_actions: int


def net(model, actions: torch.Tensor, mode: torch.Tensor) -> Net:
    """`Net` for `model` (an `mtrnn.model.MTRNN`) and the rows' action indices and modes."""
    with torch.no_grad():
        W_in, W_cc, W_out, W_oo = (w.numpy() for w in model.masked_weights())
        lam_c = (1 - 1 / model.tau_c).numpy().copy()
        kap_c = (1 / model.tau_c).numpy().copy()
        lam_c[model.mode_idx], kap_c[model.mode_idx] = 1.0, 0.0
        u0 = model.initial_potential(model.IS[actions], mode.to(model.IS)).numpy()
        b_c, b_o = model.b_c.numpy(), model.b_o.numpy().copy()
        masks = {n: b.numpy() for n, b in (("W_in", model.m_in), ("W_cc", model.m_cc),
                                           ("W_out", model.m_out), ("W_oo", model.m_oo))}
    k = model._io_ctx()
    Wk_cc, Wk_in = kap_c[:, None] * W_cc, kap_c[:, None] * W_in
    c = np.ascontiguousarray
    return Net(k=k, lam_c=lam_c, kap_c=kap_c, lam_o=1 - 1 / model.cfg.tau_io,
               kap_o=1 / model.cfg.tau_io, WkT_cc=c(Wk_cc.T), WkT_in=c(Wk_in[:k].T),
               Wk_cc=c(Wk_cc), Wk_in=c(Wk_in[:k]), bk_c=kap_c * b_c, WT_out=c(W_out[:, :k].T),
               W_out=c(W_out[:, :k]), W_oo=c(W_oo) if bool(model.m_oo.any()) else None,
               b_o=b_o, u0=u0, starts=np.array([a for a, _ in model.bounds]),
               sizes=np.array([b - a for a, b in model.bounds]), masks=masks,
               is_idx=model.is_idx, mode_idx=model.mode_idx, n_actions=model.IS.shape[0])


@dataclass
class Data:
    """One batch (or shard) in the pass's layout: time-major (T, B, N) and contiguous, with the
    loss terms that do not depend on the weights computed once."""
    q: np.ndarray
    mask: np.ndarray
    mq: np.ndarray          # mask * q
    kl_const: float         # sum of mask q log q (the entropy part of Eq 6)
    n_targets: float        # number of unmasked units x steps
    actions: np.ndarray


def data(q: torch.Tensor, mask: torch.Tensor, actions: torch.Tensor) -> Data:
    qT = np.ascontiguousarray(q.detach().numpy().transpose(1, 0, 2))
    mT = np.ascontiguousarray(mask.detach().numpy().transpose(1, 0, 2))
    mq = mT * qT
    return Data(q=qT, mask=mT, mq=mq, kl_const=float((mq * np.log(qT + EPS)).sum()),
                n_targets=float(mT.sum()), actions=actions.numpy())


@dataclass
class Result:
    """Sums over the rows of a batch (so shards add up): KL loss (Eq 6), squared error and the
    gradients of the loss by parameter name."""
    kl: float
    sq_err: float
    n_targets: float
    rows: int
    grads: dict[str, np.ndarray]


def _sigmoid(a: np.ndarray, out: np.ndarray) -> None:
    np.negative(a, out=out)
    np.exp(out, out=out)          # overflows to inf for a < -88 (the -100 mode units): y = 0
    out += 1
    np.reciprocal(out, out=out)


def _softmax_groups(u: np.ndarray, w: Net, out: np.ndarray) -> None:
    """Softmax per IO group (Eq 4) of the rows of u (M, N) into out."""
    np.subtract(u, np.maximum.reduceat(u, w.starts, axis=1).repeat(w.sizes, axis=1), out=out)
    np.exp(out, out=out)
    out /= np.add.reduceat(out, w.starts, axis=1).repeat(w.sizes, axis=1)


def run(w: Net, d: Data, open_ratio: float) -> Result:
    """Forward over the batch and the gradients of the KL loss (see the module docstring)."""
    with np.errstate(over="ignore"), blas_one_thread():
        return _run(w, d, float(open_ratio))


def _run(w: Net, d: Data, r: float) -> Result:
    qT = d.q
    T, B, N = qT.shape
    C, k = w.u0.shape[1], w.k
    dt = qT.dtype
    u_c = np.empty((T, B, C), dt)
    y_c = np.empty((T, B, C), dt)
    y_o = np.empty((T, B, N), dt)
    u_c[0] = w.u0
    _sigmoid(u_c[0], y_c[0])
    y_o[0] = qT[0]
    tmp_c, tmp_k = np.empty((B, C), dt), np.empty((B, k), dt)
    if r == 1:
        x = qT
        a_in = (qT[:-1].reshape(-1, N) @ w.WkT_in).reshape(T - 1, B, k)
        for t in range(T - 1):
            a = u_c[t + 1]
            np.matmul(y_c[t], w.WkT_cc, out=a)
            a[:, :k] += a_in[t]
            np.multiply(w.lam_c, u_c[t], out=tmp_c)
            a += tmp_c
            a += w.bk_c
            _sigmoid(a, y_c[t + 1])
        u_o = (y_c[:-1, :, :k].reshape(-1, k) @ w.WT_out).reshape(T - 1, B, N)
        u_o += w.b_o
        if w.W_oo is not None:
            u_o += (qT[:-1].reshape(-1, N) @ w.W_oo.T).reshape(T - 1, B, N)
        if w.lam_o != 0:
            u_o *= w.kap_o
            for t in range(1, T - 1):
                u_o[t] += w.lam_o * u_o[t - 1]
        _softmax_groups(u_o.reshape(-1, N), w, y_o[1:].reshape(-1, N))
    else:
        x = np.empty((T, B, N), dt)
        x[0] = qT[0]
        rq = r * qT
        u_o = np.zeros((B, N), dt)
        ao = np.empty((B, N), dt)
        for t in range(T - 1):
            a = u_c[t + 1]
            np.matmul(y_c[t], w.WkT_cc, out=a)
            np.matmul(x[t], w.WkT_in, out=tmp_k)
            a[:, :k] += tmp_k
            np.multiply(w.lam_c, u_c[t], out=tmp_c)
            a += tmp_c
            a += w.bk_c
            _sigmoid(a, y_c[t + 1])
            np.matmul(y_c[t][:, :k], w.WT_out, out=ao)
            ao += w.b_o
            if w.W_oo is not None:
                ao += x[t] @ w.W_oo.T
            if w.lam_o == 0:
                u_o = ao
            else:
                u_o = w.lam_o * u_o + w.kap_o * ao
            _softmax_groups(u_o, w, y_o[t + 1])
            np.multiply(y_o[t + 1], 1 - r, out=x[t + 1])
            x[t + 1] += rq[t + 1]
    kl = d.kl_const - float((d.mq * np.log(y_o + EPS)).sum())
    err = d.mask * (y_o - qT)
    sq_err = float(np.square(err).sum())
    dy = y_c * (1 - y_c)
    g_c = np.empty((T, B, C), dt)
    g_o = err.copy() if r == 1 else np.empty((T, B, N), dt)
    g_c[T - 1] = 0.0
    g_o[T - 1] = err[T - 1]
    if r == 1:
        if w.lam_o != 0:
            for t in range(T - 2, 0, -1):
                g_o[t] += w.lam_o * g_o[t + 1]
        # dE/dy_c(t) through a_o(t), for t = 0 .. T-2, as one product
        d_out = ((w.kap_o * g_o[1:]).reshape(-1, N) @ w.W_out).reshape(T - 1, B, k)
        for t in range(T - 2, -1, -1):
            gc = g_c[t]
            np.matmul(g_c[t + 1], w.Wk_cc, out=gc)
            gc[:, :k] += d_out[t]
            gc *= dy[t]
            np.multiply(w.lam_c, g_c[t + 1], out=tmp_c)
            gc += tmp_c
    else:
        dx = np.empty((B, N), dt)
        for t in range(T - 2, -1, -1):
            # Eq 9 for the context units; dE/du_o flows back to y_c(t) through a_o(t).
            da_o = g_o[t + 1] if w.kap_o == 1 else w.kap_o * g_o[t + 1]
            gc = g_c[t]
            np.matmul(g_c[t + 1], w.Wk_cc, out=gc)
            np.matmul(da_o, w.W_out, out=tmp_k)
            gc[:, :k] += tmp_k
            gc *= dy[t]
            np.multiply(w.lam_c, g_c[t + 1], out=tmp_c)
            gc += tmp_c
            if t == 0:
                break
            # Eq 9 for the IO units: y - y*, plus what the fed-back prediction caused
            # (dE/dx(t) = dE/da_c(t) W_in + dE/da_o(t) W_oo, times dx/dy_o = 1 - r).
            np.matmul(g_c[t + 1][:, :k], w.Wk_in, out=dx)
            if w.W_oo is not None:
                dx += da_o @ w.W_oo
            dx *= (1 - r)
            dx *= y_o[t]                                     # yv = y_o * dE/dy_o
            go = g_o[t]
            np.multiply(y_o[t], np.add.reduceat(dx, w.starts, axis=1).repeat(w.sizes, axis=1),
                        out=go)
            np.subtract(dx, go, out=go)                      # softmax Jacobian (Eq 4)
            go += err[t]
            if w.lam_o != 0:
                go += w.lam_o * g_o[t + 1]
    return Result(kl=kl, sq_err=sq_err, n_targets=d.n_targets, rows=B,
                  grads=_grads(w, d, x, y_c, g_c, g_o))


def _grads(w: Net, d: Data, x, y_c, g_c, g_o) -> dict[str, np.ndarray]:
    """Eq 10: the weight, bias and IS gradients from the stepped error terms (sums over rows)."""
    T, B, N = x.shape
    C, k = y_c.shape[2], w.k
    g_c[:, :, w.mode_idx] = 0.0
    da_c = (w.kap_c * g_c[1:]).reshape(-1, C)                  # dE/da_c(t), t = 0 .. T-2
    da_o = (w.kap_o * g_o[1:]).reshape(-1, N)                  # dE/da_o(t)
    yc_prev = y_c[:-1].reshape(-1, C)
    x_prev = x[:-1].reshape(-1, N)
    # Only the first k context units exchange with the IO layer: the other rows of W_in's and
    # columns of W_out's gradient are masked to zero anyway, so they are not computed.
    g_in = np.zeros((C, N), x.dtype)
    g_in[:k] = da_c[:, :k].T @ x_prev
    g_out = np.zeros((N, C), x.dtype)
    g_out[:, :k] = da_o.T @ yc_prev[:, :k]
    g_is = np.zeros((w.n_actions, w.is_idx.stop - w.is_idx.start), x.dtype)
    np.add.at(g_is, d.actions, g_c[0][:, w.is_idx])
    return {
        "W_in": g_in * w.masks["W_in"],
        "W_cc": (da_c.T @ yc_prev) * w.masks["W_cc"],
        "b_c": da_c.sum(0),
        "W_out": g_out * w.masks["W_out"],
        "W_oo": ((da_o.T @ x_prev) * w.masks["W_oo"] if w.W_oo is not None
                 else np.zeros((N, N), x.dtype)),
        "b_o": da_o.sum(0),
        "IS": g_is,
    }


def combine(results: list[Result]) -> tuple[float, float, dict[str, torch.Tensor]]:
    """Shards' sums, added in the given order -> (loss per sequence, MSE per unmasked unit and
    step, gradients of the loss per sequence by parameter name)."""
    B = sum(r.rows for r in results)
    kl = sum(r.kl for r in results)
    n = max(sum(r.n_targets for r in results), 1.0)
    mse = sum(r.sq_err for r in results) / n
    grads = {}
    for name in results[0].grads:
        g = results[0].grads[name].copy()
        for r in results[1:]:
            g += r.grads[name]
        grads[name] = torch.from_numpy(g / B)
    return kl / B, mse, grads
