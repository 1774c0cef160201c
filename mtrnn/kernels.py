"""The time-step loops of the MTRNN's training pass (`mtrnn.bptt`), compiled by numba.

Forward (Arie et al. 2011 Eq 3-5): context units u_c(t+1) = lam u_c(t) + kap a_c(t), y_c =
sigmoid(u_c); IO units u_o(t+1) = lam_o u_o(t) + kap_o a_o(t), y_o = softmax per IO group; the
next IO input x(t+1) = r q(t+1) + (1 - r) y_o(t+1). Backward: the error terms of Eq 9 stepped
from the last step to the first. The weight gradients of Eq 10 are whole-sequence products and
stay in `mtrnn.bptt`; `scaled_rows` makes their dE/da factors and the bias gradients.

Why compiled: an epoch is ~140 steps of six small products and ~25 elementwise ops on
(batch x 280) arrays; from Python each op cost 1-2 us of call overhead (about half of an epoch
in numpy, more in torch). Here the products are BLAS calls (`np.dot` with `out`) and the
elementwise work is loops LLVM vectorises. libm's exp is a scalar call (4 ns each, ~1.1 M per
epoch), so float32 uses Cephes' expf polynomial (`_exp`, within 2 ulp of libm, vectorised);
float64 keeps libm. fastmath lets sums be reassociated (vectorised) but never assumes no
NaN/inf, so a diverging run still shows NaN; maxima run as four interleaved maxima (`_max`).
Compiled once per machine and dtype (~10 s; `cache=True` keeps it under `__pycache__`).
Each call steps the rows b0:b1 of the batch: rows are independent, and the kernels release the
GIL (`nogil`), so `mtrnn.bptt.run` steps row ranges on separate threads at once.

`error_model="numpy"` (a division by zero gives inf, not an exception) and loops over row and
group views starting at 0 (no negative-index wrap to check) are what let the loops vectorise.

Sigmoid inputs are clipped to +-80 and softmax exponents to [-87, 88], which keeps `_exp`'s
2^z in float32's normal range: the mode units' potential of -100 gives y = 1.8e-35 instead
of 0, far below float32's resolution of the units it feeds.
"""

from __future__ import annotations

import numpy as np
from numba import njit

_FASTMATH = {"reassoc", "contract", "arcp", "nsz"}
_LOG2E = 1.44269504088896341
_LN2_HI, _LN2_LO = 0.693359375, -2.12194440e-4    # ln 2 split so z * ln2 is exact in float32


@njit(cache=True, nogil=True, error_model="numpy")
def _exp(v, bits, lo, hi):
    """v <- exp(clip(v, lo, hi)) in place; v 1-D contiguous, bits an int32 scratch as long."""
    if v.itemsize == 8:
        for i in range(v.size):
            v[i] = np.exp(min(max(v[i], lo), hi))
        return
    lo32, hi32 = np.float32(lo), np.float32(hi)
    for i in range(v.size):
        # exp(x) = 2^z exp(f), z = round(x / ln 2), |f| <= ln2 / 2 (Cephes expf)
        x = min(max(v[i], lo32), hi32)
        z = np.floor(x * np.float32(_LOG2E) + np.float32(0.5))
        f = x - z * np.float32(_LN2_HI) - z * np.float32(_LN2_LO)
        p = np.float32(1.9875691500e-4)
        p = p * f + np.float32(1.3981999507e-3)
        p = p * f + np.float32(8.3334519073e-3)
        p = p * f + np.float32(4.1665795894e-2)
        p = p * f + np.float32(1.6666665459e-1)
        p = p * f + np.float32(5.0000001201e-1)
        v[i] = p * f * f + f + np.float32(1.0)
        bits[i] = (np.int32(z) + 127) << 23          # 2^z as float32 bits
    scale = bits.view(np.float32)
    for i in range(v.size):
        v[i] *= scale[i]


@njit(cache=True, nogil=True, error_model="numpy")
def _max(u):
    """max of u (1-D) in four independent running maxima (vectorisable; max is exact in any
    order)."""
    m0 = m1 = m2 = m3 = u[0]
    n4 = u.size // 4 * 4
    for n in range(0, n4, 4):
        m0, m1 = max(m0, u[n]), max(m1, u[n + 1])
        m2, m3 = max(m2, u[n + 2]), max(m3, u[n + 3])
    for n in range(n4, u.size):
        m0 = max(m0, u[n])
    return max(max(m0, m1), max(m2, m3))


@njit(cache=True, nogil=True, fastmath=_FASTMATH, error_model="numpy")
def _sigmoid_of(e_flat, y, y_k, bits):
    """y = sigmoid(u) (B, C) from e_flat = -clip(u, +-80) (B * C, overwritten), its first k
    columns also into y_k (B, k); the caller fills e_flat in the loop that makes u."""
    B, C = y.shape
    k = y_k.shape[1]
    one = np.ones(1, y.dtype)[0]
    _exp(e_flat, bits, -88.0, 88.0)
    e = e_flat.reshape(B, C)
    for b in range(B):
        yb, ykb, eb = y[b], y_k[b], e[b]
        for i in range(C):
            yb[i] = one / (one + eb[i])
        for i in range(k):
            ykb[i] = yb[i]


@njit(cache=True, nogil=True, fastmath=_FASTMATH, error_model="numpy")
def forward(q, mq, u0, WkT_cc, WkT_in, WT_out, W_ooT, has_oo, lam_c, bk_c, b_o, lam_o, kap_o,
            starts, ends, r, u_c, y_c, y_k, y_o, x, b0, b1):
    """Fill rows b0:b1 of u_c, y_c (T, B, C), y_k = y_c[..., :k], y_o and x (T, B, N) from
    the input codes q (T, B, N) and the initial potentials u0 (B, C); return the sum over those
    rows and t >= 1 of mq log y_o (mq: the masked targets, which may differ from q; the
    model's part of Eq 6, as log-softmax: exact where y_o underflows).
    Rows are independent, so row ranges can run on separate threads (`nogil`)."""
    T, N = q.shape[0], q.shape[2]
    B = b1 - b0
    C = u0.shape[1]
    k = WkT_in.shape[1]
    G = starts.shape[0]
    dt = q.dtype
    one = np.ones(1, dt)[0]
    zero, lim, r1 = one - one, one * 80, one - r
    a, ak = np.empty((B, C), dt), np.empty((B, k), dt)
    ao, aoo, u_o = np.empty((B, N), dt), np.empty((B, N), dt), np.zeros((B, N), dt)
    e_c, e_o = np.empty(B * C, dt), np.empty(B * N, dt)
    e, eo = e_c.reshape(B, C), e_o.reshape(B, N)
    bits = np.empty(B * max(C, N), np.int32)
    msum = np.empty((B, G), dt)
    u0r = u0[b0:b1]
    u_c[0, b0:b1] = u0r
    y_o[0, b0:b1] = q[0, b0:b1]
    x[0, b0:b1] = q[0, b0:b1]
    for b in range(B):
        for i in range(C):
            e[b, i] = -min(max(u0r[b, i], -lim), lim)
    _sigmoid_of(e_c, y_c[0, b0:b1], y_k[0, b0:b1], bits)
    ll = 0.0
    for t in range(T - 1):
        xt = x[t, b0:b1]
        np.dot(y_c[t, b0:b1], WkT_cc, a)
        np.dot(xt, WkT_in, ak)
        np.dot(y_k[t, b0:b1], WT_out, ao)
        if has_oo:
            np.dot(xt, W_ooT, aoo)
        uc, un = u_c[t, b0:b1], u_c[t + 1, b0:b1]
        for b in range(B):
            ab, akb, ub, unb, eb = a[b], ak[b], uc[b], un[b], e[b]
            for i in range(k):
                ab[i] += akb[i]
            for i in range(C):
                v = ab[i] + lam_c[i] * ub[i] + bk_c[i]
                unb[i] = v
                eb[i] = -min(max(v, -lim), lim)
        _sigmoid_of(e_c, y_c[t + 1, b0:b1], y_k[t + 1, b0:b1], bits)
        mq1 = mq[t + 1, b0:b1]
        for b in range(B):
            aob, aoob, uob = ao[b], aoo[b], u_o[b]
            if has_oo:
                for n in range(N):
                    aob[n] += aoob[n]
            for n in range(N):
                uob[n] = lam_o * uob[n] + kap_o * (aob[n] + b_o[n])
            for g in range(G):
                lo, hi = starts[g], ends[g]
                ug, eg, mg = uob[lo:hi], eo[b, lo:hi], mq1[b, lo:hi]
                m = _max(ug)
                acc, msq = zero, zero
                for n in range(ug.size):
                    v = ug[n] - m
                    eg[n] = v
                    acc += mg[n] * v
                    msq += mg[n]
                ll += acc
                msum[b, g] = msq
        _exp(e_o, bits, -87.0, 88.0)
        yo, xn, qn = y_o[t + 1, b0:b1], x[t + 1, b0:b1], q[t + 1, b0:b1]
        for b in range(B):
            for g in range(G):
                lo, hi = starts[g], ends[g]
                eg, yg, xg, qg = eo[b, lo:hi], yo[b, lo:hi], xn[b, lo:hi], qn[b, lo:hi]
                s = zero
                for n in range(eg.size):
                    s += eg[n]
                ll -= np.log(s) * msum[b, g]
                inv = one / s
                for n in range(eg.size):
                    y = eg[n] * inv
                    yg[n] = y
                    xg[n] = r1 * y + r * qg[n]
    return ll


@njit(cache=True, nogil=True, fastmath=_FASTMATH, error_model="numpy")
def backward(q, mask, y_c, y_o, Wk_cc, W_out, Wk_in, W_oo, has_oo, lam_c, lam_o, kap_o,
             starts, ends, r, g_c, g_o, b0, b1):
    """Fill rows b0:b1 of the error terms g_c = dE/du_c (T, B, C) and g_o = dE/du_o (T, B, N)
    (Eq 9; through the fed-back predictions where r < 1); return those rows' masked squared
    error sum (y_o - q)^2."""
    T, C = y_c.shape[0], y_c.shape[2]
    B = b1 - b0
    N = y_o.shape[2]
    k = W_out.shape[1]
    G = starts.shape[0]
    dt = y_c.dtype
    one = np.ones(1, dt)[0]
    zero, r1 = one - one, one - r
    gcn, tk, gk = np.empty((B, C), dt), np.empty((B, k), dt), np.empty((B, k), dt)
    dx, dxo, da_o = np.empty((B, N), dt), np.empty((B, N), dt), np.empty((B, N), dt)
    sq = 0.0
    g_c[T - 1, b0:b1] = zero
    mT, yT, qT, gT = mask[T - 1, b0:b1], y_o[T - 1, b0:b1], q[T - 1, b0:b1], g_o[T - 1, b0:b1]
    for b in range(B):
        acc = zero
        mb, yb, qb, gb = mT[b], yT[b], qT[b], gT[b]
        for n in range(N):
            er = mb[n] * (yb[n] - qb[n])
            gb[n] = er
            acc += er * er
        sq += acc
    for t in range(T - 2, -1, -1):
        go1, gc1 = g_o[t + 1, b0:b1], g_c[t + 1, b0:b1]
        for b in range(B):
            db, gb = da_o[b], go1[b]
            for n in range(N):
                db[n] = kap_o * gb[n]
        np.dot(gc1, Wk_cc, gcn)
        np.dot(da_o, W_out, tk)
        yc, gc = y_c[t, b0:b1], g_c[t, b0:b1]
        for b in range(B):
            gnb, tkb, ycb, gcb, g1b = gcn[b], tk[b], yc[b], gc[b], gc1[b]
            for i in range(k):
                gnb[i] += tkb[i]
            for i in range(C):
                gcb[i] = gnb[i] * ycb[i] * (one - ycb[i]) + lam_c[i] * g1b[i]
        if t == 0:
            break
        go, yo, qt, mt = g_o[t, b0:b1], y_o[t, b0:b1], q[t, b0:b1], mask[t, b0:b1]
        if r1 != zero:
            # what the fed-back prediction caused: dE/dx(t) (1 - r) through the softmax
            for b in range(B):
                gkb, g1b = gk[b], gc1[b]
                for i in range(k):
                    gkb[i] = g1b[i]
            np.dot(gk, Wk_in, dx)
            if has_oo:
                np.dot(da_o, W_oo, dxo)
            for b in range(B):
                dxb, dob, yob = dx[b], dxo[b], yo[b]
                if has_oo:
                    for n in range(N):
                        dxb[n] += dob[n]
                for n in range(N):
                    dxb[n] *= r1 * yob[n]
                for g in range(G):
                    dg, yg = dxb[starts[g]:ends[g]], yob[starts[g]:ends[g]]
                    s = zero
                    for n in range(dg.size):
                        s += dg[n]
                    for n in range(dg.size):
                        dg[n] -= yg[n] * s
        else:
            dx[:] = zero
        for b in range(B):
            acc = zero
            mb, yb, qb, gb, g1b, dxb = mt[b], yo[b], qt[b], go[b], go1[b], dx[b]
            for n in range(N):
                er = mb[n] * (yb[n] - qb[n])
                acc += er * er
                gb[n] = dxb[n] + er + lam_o * g1b[n]
            sq += acc
    return sq


@njit(cache=True, nogil=True, error_model="numpy")
def scaled_rows(g, kap, out, sums):
    """out[t - 1, b] = kap * g[t, b] for t >= 1 (Eq 10's dE/da from the stepped error terms) and
    sums = out's column sums over all its rows. No fastmath, and the rows are added one after
    another from 0 as numpy's `out.reshape(-1, n).sum(0)` adds them: the same bits, in one pass
    instead of three."""
    T, B, n = g.shape
    zero = np.zeros(1, out.dtype)[0]
    for j in range(n):
        sums[j] = zero
    for t in range(1, T):
        for b in range(B):
            src, dst = g[t, b], out[t - 1, b]
            for j in range(n):
                v = kap[j] * src[j]
                dst[j] = v
                sums[j] += v
