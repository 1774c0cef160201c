"""The MTRNN's training pass: forward over a batch and the gradients of its KL loss by BPTT
(Arie et al. 2011 Eq 6, 8-10), hand-written on numpy arrays.

The numba backend (`mtrnn.backends.numba_backend`, through `mtrnn.shards.ShardedBPTT`) calls
`run`; `tests/test_backends.py` checks its gradients against autograd through `MTRNN.step`
(the torch backend).

The steps are stepped by `mtrnn.kernels` (compiled loops: an epoch is ~140 steps of small
products and elementwise ops, and from Python each op's call overhead cost more than its
arithmetic); the weight gradients (Eq 10) are whole-sequence products here. Each product runs
on one BLAS thread (`blas_one_thread`: two threads made these small products slower, an epoch
69-84 ms against 55 with the earlier numpy loop); instead the batch's rows are split into
lanes stepped on separate threads at once (`mtrnn.threads.in_lanes`, cut by `lane_cuts`).

The IO input is x(t) = r q(t) + (1 - r) y_o(t) with r = open_ratio (1: the paper's open loop).
With input noise (`mtrnn.data.with_input_noise`) q(t) in the input is one of the batch's noisy
variants, picked by the epoch, and the loss's targets stay the clean codes.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import torch

from mtrnn import kernels
from mtrnn.backends.sums import Result
from mtrnn.threads import blas_one_thread, in_lanes, torch_threads

EPS = 1e-12
#: Lanes are cut at multiples of this many rows: OpenBLAS's float32 kernels on the machines
#: measured (Sapphire Rapids) work in blocks of 8 rows, so a row's numbers do not depend on
#: the cut there (the same weights after 40 epochs with 1, 2 or 3 lanes); elsewhere they may,
#: which is why the lanes follow torch's threads (the app's fixed `threads`).
ROW_TILE = 8


def lane_cuts(B: int, lanes: int) -> list[int]:
    """Row boundaries of up to `lanes` lanes over B rows, cut at multiples of `ROW_TILE`."""
    cuts = {min(B, ROW_TILE * round(B * i / (lanes * ROW_TILE))) for i in range(lanes)}
    return sorted(cuts | {B})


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
    has_oo: bool          # IO units feed IO units (W_oo's mask not all zero)
    W_oo: np.ndarray      # (N, N) backward; a (1, 1) placeholder where not has_oo
    W_ooT: np.ndarray     # forward
    b_o: np.ndarray
    IS: np.ndarray        # (actions, n_is) the learned initial states
    mode_potential: float
    starts: np.ndarray    # softmax groups' first columns
    ends: np.ndarray      # and their ends
    masks: dict[str, np.ndarray]
    is_idx: slice
    mode_idx: slice

    def u0(self, d: Data) -> np.ndarray:
        """u_c(0) of d's rows, as `MTRNN.initial_potential`: the row's IS, mode x potential."""
        u = np.zeros((d.q.shape[1], self.lam_c.shape[0]), d.q.dtype)
        u[:, self.is_idx] = self.IS[d.actions]
        u[:, self.mode_idx] = (d.mode * self.mode_potential)[:, None]
        return u


def net(model) -> Net:
    """`Net` for `model` (an `mtrnn.model.MTRNN`), shared by every shard of an epoch. Its
    torch ops (elementwise) run on one thread: the same numbers, and torch's other thread
    stays asleep for the lanes that follow (`mtrnn.threads`)."""
    has_oo = model.has_oo
    with torch.no_grad(), torch_threads(1):
        W_in, W_cc, W_out = ((getattr(model, n) * m).numpy()
                             for n, m in model.weight_masks().items() if n != "W_oo")
        W_oo = (model.W_oo * model.m_oo).numpy() if has_oo else np.zeros((1, 1), W_in.dtype)
        lam_c = (1 - 1 / model.tau_c).numpy().copy()
        kap_c = (1 / model.tau_c).numpy().copy()
        lam_c[model.mode_idx], kap_c[model.mode_idx] = 1.0, 0.0
        IS = model.IS.numpy().copy()
        b_c, b_o = model.b_c.numpy(), model.b_o.numpy().copy()
        masks = {n: b.numpy() for n, b in model.weight_masks().items()}
    k = io_context(model)
    Wk_cc, Wk_in = kap_c[:, None] * W_cc, kap_c[:, None] * W_in
    c = np.ascontiguousarray
    return Net(k=k, lam_c=lam_c, kap_c=kap_c, lam_o=1 - 1 / model.cfg.tau_io,
               kap_o=1 / model.cfg.tau_io, WkT_cc=c(Wk_cc.T), WkT_in=c(Wk_in[:k].T),
               Wk_cc=c(Wk_cc), Wk_in=c(Wk_in[:k]), bk_c=kap_c * b_c, WT_out=c(W_out[:, :k].T),
               W_out=c(W_out[:, :k]), has_oo=has_oo, W_oo=W_oo, W_ooT=c(W_oo.T),
               b_o=b_o, IS=IS, mode_potential=model.cfg.mode_potential,
               starts=np.array([a for a, _ in model.bounds]),
               ends=np.array([b for _, b in model.bounds]), masks=masks,
               is_idx=model.is_idx, mode_idx=model.mode_idx)


def io_context(model) -> int:
    """k such that exactly the first k context units connect with the IO layer (in either
    direction), else all of them: the IO matmuls then skip the others' exact-zero terms."""
    io = model.m_in[:, 0].bool() | model.m_out[0].bool()
    k = int(io.sum())
    return k if bool(io[:k].all()) else model.n_ctx


@dataclass
class Data:
    """One batch (or shard) in the pass's layout: time-major (T, B, N) and contiguous, with the
    loss terms that do not depend on the weights computed once."""
    q: np.ndarray
    mask: np.ndarray
    mq: np.ndarray          # mask * q
    kl_const: float         # sum of mask q log q over t >= 1 (the entropy part of Eq 6)
    n_targets: float        # number of unmasked units x steps
    actions: np.ndarray
    mode: np.ndarray        # (B,) +1 self, -1 demonstrator
    inputs: list[np.ndarray] | None = None   # noisy input variants, each (T, B, N); None: q
    # `run`'s state arrays, kept from epoch to epoch: fresh ones cost page faults every epoch,
    # which two lanes take in turn
    work: dict = field(default_factory=dict, repr=False)


def data(q: torch.Tensor, mask: torch.Tensor, actions: torch.Tensor, mode: torch.Tensor,
         inputs: torch.Tensor | None = None) -> Data:
    """`Data` of a batch (B, T, N) and its optional noisy input variants (K, B, T, N)."""
    qT = np.ascontiguousarray(q.detach().numpy().transpose(1, 0, 2))
    ins = None if inputs is None else [np.ascontiguousarray(v.detach().numpy().transpose(1, 0, 2))
                                       for v in inputs]
    mT = np.ascontiguousarray(mask.detach().numpy().transpose(1, 0, 2))
    mq = mT * qT
    # step 0 is the given input, not a prediction: no loss term
    return Data(q=qT, mask=mT, mq=mq, kl_const=float((mq[1:] * np.log(qT[1:] + EPS)).sum()),
                n_targets=float(mT.sum()), actions=actions.numpy(),
                mode=mode.detach().numpy().astype(qT.dtype), inputs=ins)


def run(w: Net, d: Data, open_ratio: float, lanes: int | None = None, epoch: int = 0,
        ) -> Result:
    """Forward over the batch and the gradients of the KL loss (see the module docstring);
    the rows' time steps are stepped in `lanes` threads at once (default: torch's thread
    count; rows are independent until the weight gradients). `epoch` picks the noisy input
    variant, where the batch has them."""
    qT = d.q
    q_in = qT if d.inputs is None else d.inputs[epoch % len(d.inputs)]
    T, B, N = qT.shape
    C, k = w.lam_c.shape[0], w.k
    u0 = w.u0(d)
    dt = qT.dtype
    s = dt.type
    if d.work.get("shape") != (C, k):
        d.work.update(shape=(C, k), arrays=[np.empty((T, B, n), dt) for n in (C, C, k, N, N, C, N)])
    u_c, y_c, y_k, y_o, x, g_c, g_o = d.work["arrays"]
    r = s(open_ratio)

    def rows(b0: int, b1: int) -> tuple[float, float]:
        ll = kernels.forward(q_in, d.mq, u0, w.WkT_cc, w.WkT_in, w.WT_out, w.W_ooT, w.has_oo,
                             w.lam_c, w.bk_c, w.b_o, s(w.lam_o), s(w.kap_o), w.starts, w.ends, r,
                             u_c, y_c, y_k, y_o, x, b0, b1)
        sq = kernels.backward(qT, d.mask, y_c, y_o, w.Wk_cc, w.W_out, w.Wk_in, w.W_oo, w.has_oo,
                              w.lam_c, s(w.lam_o), s(w.kap_o), w.starts, w.ends, r, g_c, g_o,
                              b0, b1)
        return ll, sq

    cuts = lane_cuts(B, lanes or torch.get_num_threads())
    with blas_one_thread():
        sums = in_lanes(rows, list(zip(cuts[:-1], cuts[1:], strict=True)))
        grads = _grads(w, d, x, y_c, y_k, g_c, g_o)
    ll, sq_err = (sum(v) for v in zip(*sums, strict=True))
    return Result(kl=d.kl_const - ll, sq_err=sq_err, n_targets=d.n_targets, rows=B, grads=grads)


def _grads(w: Net, d: Data, x, y_c, y_k, g_c, g_o) -> dict[str, np.ndarray]:
    """Eq 10: the weight, bias and IS gradients from the stepped error terms (sums over rows).
    The products run in torch: on torch's threads (the app's `threads`), where BLAS is held to
    one thread for the stepped loops; these are large enough to gain from two."""
    T, B, N = x.shape
    C, k = y_c.shape[2], w.k
    g_c[:, :, w.mode_idx] = 0.0
    if "da" not in d.work or d.work["da"][0].shape != (T - 1, B, C):
        d.work["da"] = (np.empty((T - 1, B, C), x.dtype), np.empty((T - 1, B, N), x.dtype))
    da_c, da_o = d.work["da"]                                 # dE/da(t), t = 0 .. T-2
    b_c, b_o = np.empty(C, x.dtype), np.empty(N, x.dtype)     # and their sums, the biases'
    kernels.scaled_rows(g_c, w.kap_c, da_c, b_c)
    kernels.scaled_rows(g_o, np.full(N, w.kap_o, x.dtype), da_o, b_o)
    da_c, da_o = da_c.reshape(-1, C), da_o.reshape(-1, N)
    tc, to = torch.from_numpy(da_c), torch.from_numpy(da_o)
    x_prev = torch.from_numpy(x[:-1].reshape(-1, N))
    # Only the first k context units exchange with the IO layer: the other rows of W_in's and
    # columns of W_out's gradient are masked to zero anyway, so they are not computed.
    g_in = np.zeros((C, N), x.dtype)
    g_in[:k] = (tc[:, :k].T @ x_prev).numpy()
    g_out = np.zeros((N, C), x.dtype)
    g_out[:, :k] = (to.T @ torch.from_numpy(y_k[:-1].reshape(-1, k))).numpy()
    g_cc = (tc.T @ torch.from_numpy(y_c[:-1].reshape(-1, C))).numpy()
    g_is = np.zeros_like(w.IS)
    np.add.at(g_is, d.actions, g_c[0][:, w.is_idx])
    for g, name in ((g_in, "W_in"), (g_cc, "W_cc"), (g_out, "W_out")):
        g *= w.masks[name]
    return {
        "W_in": g_in,
        "W_cc": g_cc,
        "b_c": b_c,
        "W_out": g_out,
        "W_oo": ((to.T @ x_prev).numpy() * w.masks["W_oo"] if w.has_oo
                 else np.zeros((N, N), x.dtype)),
        "b_o": b_o,
        "IS": g_is,
    }
