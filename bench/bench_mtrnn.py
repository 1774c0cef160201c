"""Benchmarks of MTRNN training (issue: <= 15 ms per BPTT epoch at the paper's sizes; time to
reach the paper's MSE 0.000733; peak memory <= 2 GiB).

    python bench/bench_mtrnn.py [--epochs 3000] [--backends numba,torch]

Prints ms per epoch of each backend's training pass (`mtrnn.backends`) at the paper's sizes
(IO 280, fast 100, slow 50, the 18 shipped training sequences): the torch backend (autograd
through `MTRNN.step`) on the CPU as the baseline measured in this run, and on CUDA where a GPU
exists; the numba backend for teacher forcing (open_ratio 1) and the shipped default
(open_ratio 0.7), in one process (rows in lanes on torch's thread count, as training runs, and
in one lane) and split into two shards on two processes (`loop.shards`); one lane's floor set
by the matrix products alone (the six small products a step needs, forward and backward, plus
the weight gradients, timed bare in the same run). Then trains with the shipped defaults on
each backend until MSE <= 0.000733 and prints the epochs, the wall time it took and the ms per
training epoch (with the clip and the optimizer step; also as a ratio to the products floor,
and the steady pace: the median over stretches of 25 epochs), and the process's peak RSS.
Sets `GOMP_SPINCOUNT` as `train.py` does (mtrnn/threads.py).
"""

from __future__ import annotations

import argparse
import copy
import os
import resource
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
os.environ.setdefault("GOMP_SPINCOUNT", "3000")   # as train.py, before torch loads

import numpy as np  # noqa: E402
import torch  # noqa: E402

from mtrnn import bptt  # noqa: E402
from mtrnn.backends import numba_backend, torch_backend  # noqa: E402
from mtrnn.brain import TPMConfig  # noqa: E402
from mtrnn.model import MTRNNConfig  # noqa: E402
from mtrnn.shards import ShardedBPTT  # noqa: E402
from mtrnn.threads import blas_one_thread  # noqa: E402
from mtrnn.trainer import LoopConfig, OptimConfig, build, train_loop  # noqa: E402
from robots.demos import load_demos  # noqa: E402
from runio.process import flush_denormals  # noqa: E402


def per_epoch(fn, n: int) -> float:
    fn()
    t = time.perf_counter()
    for _ in range(n):
        fn()
    return (time.perf_counter() - t) / n * 1000


def matmul_floor(B: int, T: int, N: int, k: int, C: int) -> float:
    """ms per epoch of the products alone, on the libraries the pass uses: per step y_c W_cc,
    x W_in, y_c W_out forward and their three transposes backward (batch B; numpy's BLAS on
    one thread, as `mtrnn.kernels`), then the four weight gradients over all steps (torch, as
    `mtrnn.bptt._grads`)."""
    rng = np.random.default_rng(0)

    def r(*s):
        return rng.random(s, dtype=np.float32)

    yc, x, ck, o = r(B, C), r(B, N), r(B, k), r(B, N)
    Wcc, Win, Wout = r(C, C), r(N, k), r(k, N)
    Wcc_b, Wout_b, Win_b = r(C, C), r(N, k), r(k, N)
    tc, tk, to = r(B, C), r(B, k), r(B, N)
    bc, bk, bn = r(B, C), r(B, k), r(B, N)      # backward's outputs: the inputs stay bounded
    M = (T - 1) * B
    S, SC, SN, Sk = (torch.from_numpy(v) for v in (r(C, M), r(M, C), r(M, N), r(k, M)))
    SNt, SCk = torch.from_numpy(r(N, M)), torch.from_numpy(r(M, k))

    def epoch():
        with blas_one_thread():
            for _ in range(T - 1):
                np.dot(yc, Wcc, tc)
                np.dot(x, Win, tk)
                np.dot(ck, Wout, to)
            for _ in range(T - 1):
                np.dot(tc, Wcc_b, bc)
                np.dot(o, Wout_b, bk)
                np.dot(ck, Win_b, bn)
        Sk @ SN         # W_in (the k context rows that take IO input)
        S @ SC          # W_cc
        SNt @ SCk       # W_out (the k context columns that feed the IO units)
        SN.sum(0), SC.sum(0)

    return per_epoch(epoch, 20)


def main() -> None:
    flush_denormals()        # as the toolkit's commands run (runio.process)
    ap = argparse.ArgumentParser()
    ap.add_argument("--epochs", type=int, default=3000, help="cap for the time-to-MSE run")
    ap.add_argument("--backends", default="numba,torch",
                    help="backends of the time-to-MSE runs (comma-separated)")
    args = ap.parse_args()
    demos = load_demos(ROOT / "data/demos", actions=("RK", "UK", "UL"))
    brain, batch = build(demos, TPMConfig(), MTRNNConfig(), torch.float32)
    m = brain.model
    q, mask, mode = batch.q.float(), batch.mask.float(), batch.mode.float()
    B, T, N = q.shape
    print(f"paper sizes: IO {N}, fast {m.cfg.n_fast}, slow {m.cfg.n_slow}; {B} sequences "
          f"x {T} steps; torch {torch.__version__}, {torch.get_num_threads()} threads (and "
          f"lanes), GOMP_SPINCOUNT={os.environ.get('GOMP_SPINCOUNT')}")
    with torch_backend.training_pass(m, q, mask, batch.actions, mode) as auto:
        base = per_epoch(lambda: auto(1.0), 5)
    print(f"torch backend (autograd) on cpu, open loop: {base:7.1f} ms/epoch  (the baseline)")
    if torch.cuda.is_available():
        mc = copy.deepcopy(m).to("cuda")
        with torch_backend.training_pass(mc, q.cuda(), mask.cuda(), batch.actions,
                                         mode.cuda()) as gpu:
            for r in (1.0, LoopConfig().open_ratio):
                ms = per_epoch(lambda r=r: gpu(r), 10)
                print(f"torch backend on {torch.cuda.get_device_name()}, open_ratio {r:.1f}: "
                      f"{ms:7.1f} ms/epoch  ({base / ms:.1f}x the cpu baseline)")
    else:
        print("torch backend on cuda: no CUDA device here")
    # as training runs them: the batch is laid out once, not per epoch
    with numba_backend.training_pass(m, q, mask, batch.actions, mode) as whole:
        for r in (1.0, LoopConfig().open_ratio):
            ms = per_epoch(lambda r=r: whole(r), 20)
            print(f"numba backend, open_ratio {r:.1f}: {ms:7.1f} ms/epoch  "
                  f"({base / ms:.1f}x the torch backend; target <= 15 ms)")
    r = LoopConfig().open_ratio
    d = bptt.data(q, mask, batch.actions, mode)
    for lanes in (torch.get_num_threads(), 1):
        ms = per_epoch(lambda lanes=lanes: bptt.run(bptt.net(m), d, r, lanes=lanes), 20)
        print(f"  the pass alone, open_ratio {r:.1f}, {lanes} lane(s): {ms:7.1f} ms/epoch")
    shards = 2
    with ShardedBPTT(m, q, mask, batch.actions, mode, shards) as sharded:
        ms = per_epoch(lambda: sharded(r), 20)
        print(f"  the same in {shards} shards on {len(sharded.workers) + 1} processes: "
              f"{ms:7.1f} ms/epoch  ({base / ms:.1f}x autograd)")
    k = bptt.io_context(m)
    floor = matmul_floor(B, T, N, k, m.n_ctx)
    flop = 2 * B * (T - 1) * (2 * (m.n_ctx**2 + 2 * N * k) + 2 * k * N + m.n_ctx**2)
    print(f"matrix products alone (same shapes): {floor:7.1f} ms/epoch  ({flop / 1e6:.0f} MFLOP, "
          f"{flop / floor / 1e6:.0f} GFLOP/s): one lane's floor (the stepped products on one "
          f"core, the weight gradients on torch's threads); lanes share the stepped part out")
    for backend in args.backends.split(","):
        to_target(demos, args.epochs, backend, floor)
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(f"peak RSS: {rss:.0f} MiB (target <= 2048 MiB)")


def to_target(demos, epochs: int, backend: str, floor: float) -> None:
    """Train with the shipped defaults on `backend` until the paper's MSE; print the time."""
    brain, batch = build(demos, TPMConfig(), MTRNNConfig(), torch.float32)
    loop = LoopConfig(epochs=epochs, checkpoint_every=10**9, stop_at_target=True)
    t0 = time.perf_counter()
    stamps = []     # every log_every epochs: the steady pace, without the set-up and first epoch
    h = train_loop(brain, batch, OptimConfig(), loop, backend=backend,
                   on_log=lambda epoch, _: stamps.append((epoch, time.perf_counter())))
    print(f"[{backend} backend]")
    wall = time.perf_counter() - t0
    pace = [1000 * (t1 - t0_) / (e1 - e0)
            for (e0, t0_), (e1, t1) in zip(stamps[:-1], stamps[1:], strict=True) if e1 > e0]
    if h["epoch_at_target"] is None:
        print(f"MSE {loop.target_mse} not reached in {epochs} epochs ({wall:.1f} s); "
              f"best {min(h['mse']):.6f}")
    else:
        n = h["epoch_at_target"] + 1
        ms = 1000 * h["wall_s_at_target"] / n
        print(f"time to MSE <= {loop.target_mse}: {h['wall_s_at_target']:.1f} s "
              f"({n} epochs, {ms:.1f} ms per training epoch with the clip and the Adam step, "
              f"{ms / floor:.2f}x one lane's products floor of this run; target: train.py "
              f"<= 60 s)")
    if pace:
        print(f"training epoch, steady: {np.median(pace):.1f} ms (median over "
              f"{len(pace)} stretches of {loop.log_every} epochs; min {min(pace):.1f}; "
              f"target <= 15 ms)")


if __name__ == "__main__":
    main()
