"""The threads the MTRNN's computations run on: cores, BLAS and torch thread limits, and the
lanes that step a batch's rows in parallel (`mtrnn.bptt.run`).

torch's OpenMP threads (libgomp) spin ~8 ms after each parallel op before they sleep, on the
core a second lane needs, so `train.py` (and `bench/bench_mtrnn.py`) set `GOMP_SPINCOUNT=3000`
(~0.2 ms) before torch loads, unless the environment sets it; small-op torch code loses by it,
so the other commands keep the default (measured: docs/results.md, *Threads and shards*). The
optimizer step and `bptt.net`'s elementwise ops run on one torch thread (`torch_threads`; the
same numbers), so nothing wakes the other thread just before the lanes.
"""

from __future__ import annotations

import multiprocessing as mp
import os
from collections.abc import Callable, Sequence
from concurrent.futures import ThreadPoolExecutor
from contextlib import contextmanager

import torch
from threadpoolctl import ThreadpoolController

_BLAS: list[ThreadpoolController] = []
_POOL: list[ThreadPoolExecutor] = []


def cores() -> int:
    """The cores this process may run on."""
    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()


def fork_map(fn: Callable, jobs: Sequence, workers: int | None = None,
             init: Callable | None = None, initargs: tuple = ()) -> list:
    """[fn(job) for job in jobs], shared out over `workers` forked processes (default: one per
    core), each first calling init(*initargs); in this process where one worker is asked for or
    the platform cannot fork (then init runs here)."""
    n = min(len(jobs), workers or cores() or 1)
    if n > 1 and "fork" in mp.get_all_start_methods():
        with mp.get_context("fork").Pool(n, init, initargs) as pool:
            return pool.map(fn, jobs)
    if init is not None:
        init(*initargs)
    return [fn(j) for j in jobs]


@contextmanager
def blas_one_thread():
    """numpy's (and numba's) BLAS held to one thread per call."""
    # one controller per process: finding the BLAS libraries again costs ~1.5 ms an epoch.
    # numba's gemm calls SciPy's own OpenBLAS, which loads only on first use: load it first,
    # or the controller misses it and every kernel's gemm runs on all cores (two train.py
    # runs with threads=1 side by side then took 15x as long: docs/results.md)
    if not _BLAS:
        import scipy.linalg.cython_blas  # noqa: F401

        _BLAS.append(ThreadpoolController())
    with _BLAS[0].limit(limits=1, user_api="blas"):
        yield


@contextmanager
def torch_threads(n: int):
    """torch on n threads inside the block."""
    before = torch.get_num_threads()
    torch.set_num_threads(n)
    try:
        yield
    finally:
        torch.set_num_threads(before)


def in_lanes(fn, ranges: list[tuple]) -> list:
    """[fn(*r) for r in ranges], the first in this thread and the rest on pool threads at once
    (fn must release the GIL to gain: the numba kernels are `nogil`)."""
    if len(ranges) == 1:
        return [fn(*ranges[0])]
    if not _POOL or _POOL[0]._max_workers < len(ranges) - 1:
        if _POOL:
            _POOL.pop().shutdown()
        _POOL.append(ThreadPoolExecutor(len(ranges) - 1, thread_name_prefix="mtrnn-lane"))
    futures = [_POOL[0].submit(fn, *r) for r in ranges[1:]]
    first = fn(*ranges[0])
    return [first] + [f.result() for f in futures]


def _forget_pool() -> None:
    _POOL.clear()       # a forked child has none of the parent's threads


os.register_at_fork(after_in_child=_forget_pool)
