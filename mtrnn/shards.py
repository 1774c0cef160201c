"""Data-parallel BPTT: a batch's rows split into fixed shards, each run by `mtrnn.bptt.run`, and
the shards' sums added in shard order (`mtrnn.backends.sums`).

The split, not the machine, sets the float sums: the shards run in forked worker processes
where there are cores for them and one after another in this process where there are not
(`processes=1`, or no fork), with the same numbers either way, so a seeded run is reproducible
on any machine for a given `shards`. The workers share a parameter buffer and a result buffer
with this process (shared memory) and are told to go by a pipe; each epoch costs two copies of
the ~185k parameters. The same split is what training over several machines would do.

On the 2-core VM two shards were slower than one (docs/results.md, *Threads and shards*): the
split is for machines with free cores.
"""

from __future__ import annotations

import multiprocessing as mp
import traceback

import numpy as np
import torch

from mtrnn import bptt
from mtrnn.backends.sums import Result, normalise, total
from mtrnn.threads import cores


class ShardedBPTT:
    """The numba training pass over (q, mask, actions, mode) split into `shards` row shards
    (see the module docstring). Call it with an open_ratio once per epoch; use it as a context
    manager (or call `close`) so its worker processes end."""

    def __init__(self, model, q: torch.Tensor, mask: torch.Tensor, actions: torch.Tensor,
                 mode: torch.Tensor, shards: int = 2, processes: int | None = None,
                 inputs: torch.Tensor | None = None):
        if shards < 1:
            raise ValueError(f"shards must be >= 1, got {shards}")
        self.model = model
        B = q.shape[0]
        self.rows = [torch.as_tensor(i) for i in np.array_split(np.arange(B), min(shards, B))]
        self.data = [bptt.data(q[i], mask[i], actions[i], mode[i],
                               None if inputs is None else inputs[:, i]) for i in self.rows]
        n = len(self.rows)
        procs = min(n, processes or cores() or 1)
        if "fork" not in mp.get_all_start_methods():
            procs = 1
        # shard j runs in process j % procs (0: this one)
        self.mine = [j for j in range(n) if j % procs == 0]
        self.names = [name for name, _ in model.named_parameters()]
        self.shapes = [p.shape for _, p in model.named_parameters()]
        self.sizes = [p.numel() for _, p in model.named_parameters()]
        self.workers, self.conns = [], []
        if procs > 1:
            dt = next(model.parameters()).dtype
            self.params = torch.zeros(sum(self.sizes), dtype=dt).share_memory_()
            self.out = torch.zeros(n, sum(self.sizes) + 4, dtype=torch.float64).share_memory_()
            ctx = mp.get_context("fork")
            for w in range(1, procs):
                parent, child = ctx.Pipe()
                p = ctx.Process(target=self._serve, args=(child, [j for j in range(n)
                                                                  if j % procs == w]),
                                daemon=True)
                p.start()
                child.close()
                self.workers.append(p)
                self.conns.append(parent)

    # -- in this process ---------------------------------------------------------------------
    def __call__(self, open_ratio: float, epoch: int = 0,
                 ) -> tuple[float, float, dict[str, torch.Tensor]]:
        """One epoch: (loss per sequence, MSE, gradients by parameter name)."""
        return normalise(self.sums(open_ratio, epoch))

    def sums(self, open_ratio: float, epoch: int = 0) -> Result:
        """One epoch's sums over the rows (what `mtrnn.distributed` adds across ranks)."""
        if self.workers:
            with torch.no_grad():
                torch.cat([p.reshape(-1) for p in self.model.parameters()], out=self.params)
            for c in self.conns:
                c.send((float(open_ratio), int(epoch)))
        w = bptt.net(self.model)
        results = {j: self._run(w, j, open_ratio, epoch) for j in self.mine}
        for c in self.conns:
            msg = c.recv()
            if msg != "ok":
                raise RuntimeError(f"BPTT worker failed:\n{msg}")
        for j in range(len(self.rows)):
            if j not in results:
                results[j] = self._unpack(j)
        return total([results[j] for j in range(len(self.rows))])

    def _run(self, w: bptt.Net, j: int, open_ratio: float, epoch: int) -> Result:
        return bptt.run(w, self.data[j], open_ratio, epoch=epoch)

    def _unpack(self, j: int) -> Result:
        row = self.out[j].numpy()
        kl, sq, n, rows = row[:4]
        grads, s = {}, 4
        for name, shape, size in zip(self.names, self.shapes, self.sizes, strict=True):
            grads[name] = row[s:s + size].reshape(tuple(shape)).astype(self.data[j].q.dtype)
            s += size
        return Result(kl=float(kl), sq_err=float(sq), n_targets=float(n), rows=int(rows),
                           grads=grads)

    def close(self) -> None:
        for c in self.conns:
            try:
                c.send(None)
            except (BrokenPipeError, OSError):
                pass
        for p in self.workers:
            p.join(timeout=5)
            if p.is_alive():
                p.terminate()
        self.workers, self.conns = [], []

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    # -- in a worker -------------------------------------------------------------------------
    def _serve(self, conn, shards: list[int]) -> None:
        torch.set_num_threads(1)             # one core per worker, no thread pool across the fork
        views, s = [], 0
        for shape, size in zip(self.shapes, self.sizes, strict=True):
            views.append(self.params[s:s + size].view(shape))
            s += size
        while True:
            msg = conn.recv()
            if msg is None:
                return
            open_ratio, epoch = msg
            try:
                with torch.no_grad():
                    for p, v in zip(self.model.parameters(), views, strict=True):
                        p.copy_(v)
                w = bptt.net(self.model)
                for j in shards:
                    r = self._run(w, j, open_ratio, epoch)
                    row = self.out[j].numpy()
                    row[:4] = (r.kl, r.sq_err, r.n_targets, r.rows)
                    row[4:] = np.concatenate([r.grads[n].reshape(-1) for n in self.names])
                conn.send("ok")
            except Exception:                # reported to the parent, which raises it
                conn.send(traceback.format_exc())
