"""Data-parallel training over processes: `torchrun --nproc_per_node=N train.py
loop.distributed=true`.

Each of the N ranks runs its backend's training pass (`mtrnn.backends`) over its share of the
sequences, the rows `np.array_split` gives rank r of N (the same split as `loop.shards=N`
in one process, `mtrnn.shards`), and the ranks' sums (`mtrnn.backends.sums`) are all-reduced
before the one normalisation. Every rank then takes the same optimizer step on the same
gradients, so the ranks' weights stay equal without being sent again. The process group is
gloo on the CPU and nccl on CUDA, set up from the variables torchrun exports (RANK,
WORLD_SIZE, LOCAL_RANK, MASTER_ADDR, MASTER_PORT).

With two ranks the all-reduced sum is a + b, which is what `loop.shards=2` adds in one
process: on the numba backend, with one thread per rank (`threads=1`), two ranks train the
same weights bit for bit as `loop.shards=2 threads=1` in one process (`tests/test_distributed.py`).
Against an unsplit batch (`loop.shards=1`) the float sums differ in their order, so the
weights agree within a float tolerance, not bit for bit.
"""

from __future__ import annotations

import os
from dataclasses import dataclass

import numpy as np
import torch
import torch.distributed as dist

from mtrnn.backends.sums import Result, normalise

ENV = ("RANK", "WORLD_SIZE", "LOCAL_RANK", "MASTER_ADDR", "MASTER_PORT")
HOW = "start it with torchrun, e.g. torchrun --standalone --nproc_per_node=2 train.py " \
      "loop.distributed=true threads=1"


@dataclass(frozen=True)
class Ranks:
    rank: int
    world: int
    local_rank: int

    @property
    def writes(self) -> bool:
        """Rank 0 alone writes checkpoints, logs, TensorBoard and summary.json."""
        return self.rank == 0


def launched() -> Ranks | None:
    """The ranks torchrun (or any launcher that sets its variables) started this process
    among; None when it was not started by one."""
    if "RANK" not in os.environ or "WORLD_SIZE" not in os.environ:
        return None
    return Ranks(int(os.environ["RANK"]), int(os.environ["WORLD_SIZE"]),
                 int(os.environ.get("LOCAL_RANK", os.environ["RANK"])))


def env_problems() -> list[str]:
    """Why `loop.distributed=true` cannot start in this process."""
    missing = [k for k in ENV if k not in os.environ]
    if missing:
        return [f"loop.distributed=true: {', '.join(missing)} not set; {HOW}"]
    return []


def backend_for(device: str) -> str:
    """The process group's backend for a device: nccl on CUDA, gloo elsewhere."""
    return "nccl" if torch.device(device).type == "cuda" else "gloo"


def init(device: str) -> tuple[Ranks, str]:
    """Join the process group (gloo on the CPU, nccl on CUDA); returns this process's ranks
    and its device (`cuda` becomes `cuda:<local rank>`)."""
    problems = env_problems()
    if problems:
        raise RuntimeError(problems[0])
    ranks = launched()
    cuda = torch.device(device).type == "cuda"
    if cuda and torch.device(device).index is None:
        device = f"cuda:{ranks.local_rank}"
    if not dist.is_initialized():
        dist.init_process_group(backend_for(device))
    return ranks, device


def close() -> None:
    """Leave the process group (after the last all-reduce every rank has its weights)."""
    if dist.is_initialized():
        dist.destroy_process_group()


def rows(n: int, ranks: Ranks) -> torch.Tensor:
    """The batch rows rank r trains on: the r-th of `world` near-equal consecutive parts."""
    if ranks.world > n:
        raise ValueError(f"{ranks.world} ranks for {n} sequences: each rank needs at least one "
                         "(use fewer processes)")
    return torch.as_tensor(np.array_split(np.arange(n), ranks.world)[ranks.rank])


def broadcast_(tensors: list[torch.Tensor]) -> None:
    """Overwrite each tensor with rank 0's, in place (the model's initial weights and the
    batch's codes: on different machines their floats could differ in the last bits)."""
    for t in tensors:
        dist.broadcast(t.data, src=0)


class AllReducedPass:
    """A backend's training pass over this rank's rows whose sums are all-reduced over the
    ranks: called like the pass it wraps, (loss per sequence, MSE, gradients), for the whole
    batch."""

    def __init__(self, inner):
        self.inner = inner

    def __call__(self, open_ratio: float, epoch: int = 0,
                 ) -> tuple[float, float, dict[str, torch.Tensor]]:
        return normalise(self.sums(open_ratio, epoch))

    def sums(self, open_ratio: float, epoch: int = 0) -> Result:
        mine = self.inner.sums(open_ratio, epoch)
        names = list(mine.grads)
        grads = [torch.as_tensor(mine.grads[n]) for n in names]
        flat = torch.cat([g.reshape(-1) for g in grads])
        scalars = torch.tensor([mine.kl, mine.sq_err, mine.n_targets, mine.rows],
                               dtype=torch.float64, device=flat.device)
        dist.all_reduce(scalars)
        dist.all_reduce(flat)
        out, s = {}, 0
        for n, g in zip(names, grads, strict=True):
            out[n] = flat[s:s + g.numel()].view(g.shape)
            s += g.numel()
        kl, sq, n_t, b = scalars.tolist()
        return Result(kl=kl, sq_err=sq, n_targets=n_t, rows=int(b), grads=out)

    def close(self) -> None:
        self.inner.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
