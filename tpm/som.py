"""Kohonen self-organising map as a topology-preserving map (TPM), Arie et al. (2011) Sec 2.2.2.

Training is the batch SOM (Kohonen 2001): every epoch assigns each sample to its best-matching
unit and moves each reference vector to the neighbourhood-weighted mean of the samples, with a
Gaussian lattice neighbourhood shrinking geometrically from `radius_start` to `radius_end`. It
is deterministic for a seed, vectorised over all samples and runs on CPU or GPU.

    q_i = exp(-||k_i - x||^2 / sigma) / sum_j exp(-||k_j - x||^2 / sigma)     (Eq 1, encode)
    x_hat = sum_i y_i k_i                                                     (Eq 2, decode)

sigma is the paper's 0.1 by default; because squared distances grow with a modality's dimension
(8 arm joints, 2 neck joints, 192 retina cells) the config gives each map its own sigma.

Eq 2 is a weighted mean of reference vectors, so it lies inside their hull: a sample near the
map's border decodes pulled toward the interior (the SOM border effect; the arm's farthest
reaches come back short). `invert` is the maximum-likelihood alternative, the x whose own Eq-1
code best explains y: it minimises KL(y || q(x)), whose gradient is
(2 / sigma) (sum_i q_i(x) k_i - sum_i y_i k_i), by descent with step sigma / 2 from Eq 2's
estimate, i.e. x <- x + (Eq2(y) - Eq2(q(x))).
"""

from __future__ import annotations

from dataclasses import dataclass

import torch


@dataclass
class SOMConfig:
    rows: int = 10
    cols: int = 10
    sigma: float = 0.1          # Eq 1's sigma for this modality
    epochs: int = 60
    radius_start: float | None = None  # lattice units; None: half the larger side
    radius_end: float = 0.5
    seed: int = 0

    def validate(self, where: str = "som") -> list[str]:
        p = []
        if self.rows < 1 or self.cols < 1 or self.rows * self.cols < 2:
            p.append(f"{where}: rows x cols must be at least 2 units, got {self.rows} x "
                     f"{self.cols}")
        if self.rows * self.cols > 10_000:
            p.append(f"{where}: rows x cols {self.rows * self.cols} exceeds 10000 units")
        if not self.sigma > 0:
            p.append(f"{where}.sigma must be > 0, got {self.sigma}")
        if not 1 <= self.epochs <= 10_000:
            p.append(f"{where}.epochs must be in 1..10000, got {self.epochs}")
        start = self.radius_start if self.radius_start is not None else \
            max(self.rows, self.cols) / 2
        if not 0 < self.radius_end <= start:
            p.append(f"{where}: radius_end must be in (0, radius_start] (radius_start "
                     f"{start:g}), got {self.radius_end}")
        if self.seed < 0:
            p.append(f"{where}.seed must be >= 0, got {self.seed}")
        return p


class SOM(torch.nn.Module):
    """A trained map: reference vectors `ref` (rows*cols, dim) are a frozen buffer."""

    def __init__(self, cfg: SOMConfig, dim: int):
        super().__init__()
        self.cfg = cfg
        r, c = torch.meshgrid(torch.arange(cfg.rows), torch.arange(cfg.cols), indexing="ij")
        self.register_buffer("grid", torch.stack([r.flatten(), c.flatten()], 1).double())
        self.register_buffer("ref", torch.zeros(cfg.rows * cfg.cols, dim, dtype=torch.float64))

    @property
    def size(self) -> int:
        return self.cfg.rows * self.cfg.cols

    def fit(self, x: torch.Tensor) -> SOM:
        """Batch-SOM training on samples x (N, dim)."""
        x = x.to(self.ref.device, torch.float64)
        cfg = self.cfg
        gen = torch.Generator().manual_seed(cfg.seed)
        idx = torch.randperm(len(x), generator=gen)[: self.size]
        if len(idx) < self.size:  # fewer samples than units: repeat them
            idx = idx.repeat(self.size // len(idx) + 1)[: self.size]
        ref = x[idx.to(x.device)].clone()
        r0 = cfg.radius_start or max(cfg.rows, cfg.cols) / 2
        lattice_d2 = torch.cdist(self.grid, self.grid) ** 2
        for e in range(cfg.epochs):
            radius = r0 * (cfg.radius_end / r0) ** (e / max(cfg.epochs - 1, 1))
            bmu = torch.cdist(x, ref).argmin(1)
            h = torch.exp(-lattice_d2[bmu] / (2 * radius**2))  # (N, units)
            ref = (h.T @ x) / h.sum(0).clamp_min(1e-12)[:, None]
        self.ref.copy_(ref)
        return self

    def sq_dist(self, x: torch.Tensor) -> torch.Tensor:
        return torch.cdist(x.to(self.ref), self.ref) ** 2

    def encode(self, x: torch.Tensor) -> torch.Tensor:
        """Eq 1: (..., dim) -> (..., units) softmax population code."""
        shape = x.shape[:-1]
        d2 = self.sq_dist(x.reshape(-1, x.shape[-1]))
        return torch.softmax(-d2 / self.cfg.sigma, dim=-1).reshape(*shape, self.size)

    def decode(self, y: torch.Tensor) -> torch.Tensor:
        """Eq 2: (..., units) activations -> (..., dim) sensor vector."""
        return y.to(self.ref) @ self.ref

    def invert(self, y: torch.Tensor, iters: int = 10) -> torch.Tensor:
        """(..., units) activations -> (..., dim): the maximum-likelihood decode (module
        docstring), `iters` steps from Eq 2's estimate; 0 steps is Eq 2."""
        m = self.decode(y)
        x = m
        for _ in range(iters):
            x = x + (m - self.decode(self.encode(x)))
        return x

    def quantisation_error(self, x: torch.Tensor) -> float:
        """Mean distance from each sample to its best-matching reference vector."""
        return float(self.sq_dist(x).min(1).values.sqrt().mean())

    def topographic_error(self, x: torch.Tensor) -> float:
        """Share of samples whose two best-matching units are not lattice neighbours."""
        two = self.sq_dist(x).topk(2, largest=False).indices
        d = (self.grid[two[:, 0]] - self.grid[two[:, 1]]).abs().max(1).values
        return float((d > 1).double().mean())
