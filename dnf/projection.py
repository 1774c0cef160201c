"""Couplings between fields of different dimension (Sandamirskaya et al., NARLE, Sec 2.1: "DNFs of
different dimensionality may be coupled through the external-input term I(x, t) of Eq 1"), as
the DNF toolkits' projection elements do (cedar's Projection, cosivina's SumDimension and
ExpandDimension2D):

- project: the source's output f(u) summed, or its maximum taken, along the dimensions
  `reduce` of the source;
- expand: what remains is laid along the target's dimensions `onto` (one per remaining source
  dimension, in order) and copied along every other dimension of the target.

A 0-D node (a field of one neuron) is the limit: every dimension of a field reduced gives a
node's input (with `mode: max`, a node that is on iff the field has a peak); a node's output
expanded over a field is a uniform input. The target gets `weight` x the mapped output, every
step, graded (not gated like `connections`).

    projections:
      - {source: colour_space, target: colour, reduce: [1], mode: max, weight: 2.0}
      - {source: colour, target: colour_space, onto: [0], weight: 1.5}
"""

from __future__ import annotations

from dataclasses import dataclass, field

import torch

MODES = ("sum", "max")


@dataclass
class ProjectionConfig:
    source: str = ""
    target: str = ""
    reduce: list[int] = field(default_factory=list)   # source dimensions projected away
    mode: str = "sum"                                   # sum | max along them
    # the target dimension of each remaining source dimension (default: 0, 1, ... in order)
    onto: list[int] | None = None
    weight: float = 1.0

    def targets(self, n_left: int) -> list[int]:
        return list(range(n_left)) if self.onto is None else list(self.onto)

    def problems(self, where: str, source_grid: tuple[int, ...] | None,
                 target_grid: tuple[int, ...] | None) -> list[str]:
        """What keeps the two grids (None: an unknown field) from being coupled this way."""
        p = []
        if self.mode not in MODES:
            p.append(f"{where}: mode must be sum or max, got {self.mode!r}")
        if source_grid is None or target_grid is None:
            return p
        ds, dt = len(source_grid), len(target_grid)
        bad = [d for d in self.reduce if not 0 <= d < ds]
        if bad or len(set(self.reduce)) != len(self.reduce):
            p.append(f"{where}: reduce {self.reduce} must be distinct dimensions of the "
                     f"{ds}-D source")
            return p
        left = [d for d in range(ds) if d not in self.reduce]
        onto = self.targets(len(left))
        if len(onto) != len(left) or len(set(onto)) != len(onto) \
                or not all(0 <= d < dt for d in onto):
            p.append(f"{where}: incompatible dimensions: the {ds}-D source keeps {len(left)} "
                     f"(reduce {self.reduce}), which must go onto as many distinct dimensions "
                     f"of the {dt}-D target (onto {onto})")
            return p
        for s, t in zip(left, onto, strict=True):
            if source_grid[s] != target_grid[t]:
                p.append(f"{where}: incompatible dimensions: source dimension {s} has "
                         f"{source_grid[s]} neurons, target dimension {t} {target_grid[t]}")
        return p


class Projection:
    """The mapping of one `ProjectionConfig` between two grids, on flat (n,) outputs."""

    def __init__(self, cfg: ProjectionConfig, source_grid: tuple[int, ...],
                 target_grid: tuple[int, ...]):
        self.cfg = cfg
        self.sg, self.tg = tuple(source_grid), tuple(target_grid)
        left = [d for d in range(len(self.sg)) if d not in cfg.reduce]
        onto = cfg.targets(len(left))
        # the kept source dimensions in the order of the target dimensions they go onto
        order = sorted(range(len(left)), key=lambda i: onto[i])
        self.permute = order
        self.view = [self.tg[d] if d in onto else 1 for d in range(len(self.tg))]

    def __call__(self, f: torch.Tensor) -> torch.Tensor:
        """(n_target,) input from the source's flat output f (n_source,), before `weight`."""
        x = f.reshape(self.sg) if self.sg else f.reshape(())
        if self.cfg.reduce:
            dims = tuple(self.cfg.reduce)
            x = x.sum(dims) if self.cfg.mode == "sum" else x.amax(dims)
        if x.dim() > 1:
            x = x.permute(self.permute)
        x = x.reshape(self.view) if self.tg else x.reshape(())
        return x.expand(self.tg).reshape(-1) if self.tg else x.reshape(1)
