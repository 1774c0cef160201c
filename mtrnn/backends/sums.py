"""What one training pass over a batch adds up (Arie et al. 2011 Eq 6 and the gradients of
Eq 8-10, summed over the batch's rows), so that passes over parts of a batch add up to the pass
over the whole: the shards of `mtrnn.shards` and the ranks of `mtrnn.distributed`.

Float sums depend on their order, so the order is fixed: parts are added first to last, and
the whole is normalised once at the end (`normalise`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import torch


@dataclass
class Result:
    """Sums over the rows of a batch: KL loss (Eq 6), squared error, unmasked targets, rows,
    and the KL loss's gradients by parameter name (numpy arrays from the numba backend,
    tensors from the torch backend)."""
    kl: float
    sq_err: float
    n_targets: float
    rows: int
    grads: dict[str, np.ndarray | torch.Tensor]


def total(results: list[Result]) -> Result:
    """The parts' sums added in the given order."""
    grads = {}
    for name in results[0].grads:
        g = results[0].grads[name]
        for r in results[1:]:
            g = g + r.grads[name]
        grads[name] = g
    return Result(kl=sum(r.kl for r in results), sq_err=sum(r.sq_err for r in results),
                  n_targets=sum(r.n_targets for r in results),
                  rows=sum(r.rows for r in results), grads=grads)


def normalise(r: Result) -> tuple[float, float, dict[str, torch.Tensor]]:
    """A batch's sums -> (loss per sequence, MSE per unmasked unit and step, gradients of the
    loss per sequence by parameter name)."""
    B = r.rows
    return (r.kl / B, r.sq_err / max(r.n_targets, 1.0),
            {name: torch.as_tensor(g / B) for name, g in r.grads.items()})
