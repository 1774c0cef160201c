"""Lateral-interaction kernels of Amari fields (Erlhagen 2014, Eq 2).

A kernel is a function w(d) of the distance d between two neurons (in neurons, i.e. grid
steps); `matrix(n)` turns it into the (n, n) interaction matrix of a field of n neurons, so the
lateral input is f(u) @ W (the integral of Eq 1 as a sum over neurons, dx = 1); `matrix_at`
does the same for neurons at any positions (a 2-D field: w of the Euclidean distance).

- `gauss_global`: A exp(-d^2 / 2 sigma^2) - w_inhib  (Erlhagen 2014 Eq 2: local excitation, constant
  global inhibition: one winner, a decision field);
- `mexican_hat`: A exp(-d^2 / 2 sigma^2) - A_inh exp(-d^2 / 2 sigma_inh^2) - w_inhib;
- any kernel with `cutoff`: w = 0 beyond that distance (limited range, so separate bumps do not
  compete: multi-bump working memory, Erlhagen 2014 Sec 3, OML and CSGL).

The conventions of the DNF toolkits (cosivina's `LateralInteractions1D/2D`, cedar's kernels),
for comparing results with them (`matrix_at`, `tests/test_dnf_conventions.py`):

- `normalized`: each local Gaussian is divided by its sum over the kernel's samples before it
  is scaled by its amplitude (so A is the excitation's total weight, not its peak);
- `cutoff_factor`: the local Gaussians are truncated beyond ceil(cutoff_factor x the larger
  sigma of the non-zero ones), while the global inhibition stays on every neuron (unlike
  `cutoff`, which cuts the whole kernel);
- a field's boundary (`FieldConfig.circular`): on a circular field the distance wraps around
  (a ring, or a torus in 2-D), each neuron counted once: offsets -floor((n-1)/2) ..
  ceil((n-1)/2) along a dimension of n neurons, as cosivina's circular convolution.

cosivina's defaults are normalized, cutoff_factor 5 and circular; ours are the papers' plain
kernel (not normalized, no cutoff, a non-circular field), as the shipped architectures use.
"""

from __future__ import annotations

from dataclasses import dataclass
from math import erf, pi, sqrt

import numpy as np

KINDS = ("gauss_global", "mexican_hat")


@dataclass(frozen=True)
class KernelConfig:
    kind: str = "gauss_global"
    A: float = 4.0              # excitation amplitude
    sigma: float = 3.0          # excitation width (neurons)
    w_inhib: float = 0.5        # constant (global) inhibition
    A_inh: float = 0.0          # mexican_hat: inhibitory Gaussian amplitude
    sigma_inh: float = 10.0     # mexican_hat: its width
    cutoff: float = 0.0         # > 0: no interaction beyond this distance (neurons)
    normalized: bool = False    # local Gaussians divided by their sum over the kernel's samples
    cutoff_factor: float = 0.0  # > 0: local terms cut beyond this many sigmas; global stays

    def validate(self, where: str) -> list[str]:
        p = []
        if self.kind not in KINDS:
            p.append(f"{where}: kernel kind {self.kind!r} unknown; known {KINDS}")
        if not self.sigma > 0:
            p.append(f"{where}: kernel.sigma must be > 0, got {self.sigma}")
        if self.kind == "mexican_hat" and not self.sigma_inh > 0:
            p.append(f"{where}: kernel.sigma_inh must be > 0, got {self.sigma_inh}")
        if self.cutoff < 0:
            p.append(f"{where}: kernel cutoff must be >= 0")
        if self.cutoff_factor < 0:
            p.append(f"{where}: kernel cutoff_factor must be >= 0, got {self.cutoff_factor}")
        return p

    def w(self, d: np.ndarray) -> np.ndarray:
        d = np.asarray(d, float)
        w = self.A * np.exp(-d**2 / (2 * self.sigma**2)) - self.w_inhib
        if self.kind == "mexican_hat":
            w = w - self.A_inh * np.exp(-d**2 / (2 * self.sigma_inh**2))
        if self.cutoff > 0:
            w = np.where(np.abs(d) <= self.cutoff, w, 0.0)
        return w

    def matrix(self, n: int) -> np.ndarray:
        i = np.arange(n)
        return self.w(i[:, None] - i[None, :])

    def matrix_at(self, coords: np.ndarray, periods: tuple[int, ...] | None = None,
                  ) -> np.ndarray:
        """Interaction matrix between neurons at `coords` (n, dims): w of their Euclidean
        distance; a 2-D field's kernel is the radial w(|x - x'|). `periods` (the field's
        neurons along each dimension) makes the distance circular (see the module
        docstring), as `normalized` and `cutoff_factor` change the local terms."""
        diff = coords[None, :, :] - coords[:, None, :]
        if periods is None and not self.normalized and not self.cutoff_factor:
            return self.w(np.sqrt((diff ** 2).sum(-1)))
        # offsets along each dimension, in the window of samples the kernel has there
        lo, hi = self._window(coords, periods)
        if periods is not None:
            n = np.asarray(periods, float)
            diff = np.mod(diff + lo, n) - lo
        inside = np.all((diff >= -lo) & (diff <= hi), axis=-1)
        d2 = (diff ** 2).sum(-1)
        w = np.where(inside, self._local(d2, lo, hi), 0.0) - self.w_inhib
        if self.cutoff > 0:
            w = np.where(np.sqrt(d2) <= self.cutoff, w, 0.0)
        return w

    def _window(self, coords: np.ndarray, periods) -> tuple[np.ndarray, np.ndarray]:
        """Offsets -lo .. hi the local terms reach along each dimension (cosivina's
        kernelRangeLeft and kernelRangeRight)."""
        extent = np.round(coords.max(0) - coords.min(0)).astype(int) + 1 if periods is None \
            else np.asarray(periods, int)
        sigmas = [self.sigma] if self.A != 0 else []
        if self.kind == "mexican_hat" and self.A_inh != 0:
            sigmas.append(self.sigma_inh)
        reach = np.ceil(self.cutoff_factor * max(sigmas, default=0.0)) if self.cutoff_factor \
            else np.inf
        if periods is None:
            lo = hi = np.minimum(reach, extent - 1)
        else:
            lo = np.minimum(reach, np.floor((extent - 1) / 2))
            hi = np.minimum(reach, np.ceil((extent - 1) / 2))
        return np.asarray(lo, float), np.asarray(hi, float)

    def _local(self, d2: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
        """The Gaussian terms at squared distances d2, each divided by its sum over the
        window's samples when `normalized`."""
        def gauss(sigma: float) -> np.ndarray:
            g = np.exp(-d2 / (2 * sigma**2))
            if self.normalized:
                # separable: the sum over the box of samples is the product of 1-D sums
                z = np.prod([np.exp(-np.arange(-a, b + 1) ** 2 / (2 * sigma**2)).sum()
                             for a, b in zip(lo, hi, strict=True)])
                g = g / z
            return g
        w = self.A * gauss(self.sigma)
        if self.kind == "mexican_hat":
            w = w - self.A_inh * gauss(self.sigma_inh)
        return w

    def W_integral(self, a: float) -> float:
        """Amari's W(a) = integral_0^a w(x) dx (Erlhagen 2014 Eq 5), for gauss_global without
        cutoff."""
        if self.kind != "gauss_global" or self.cutoff:
            raise ValueError("W_integral is closed-form for gauss_global without cutoff only")
        return self.A * self.sigma * sqrt(pi / 2) * erf(a / (self.sigma * sqrt(2))) \
            - self.w_inhib * a

    def W_max(self) -> tuple[float, float]:
        """(W_m, argmax): W's maximum over a > 0, where w(a) = 0 (Erlhagen 2014 Eq 9)."""
        if self.w_inhib <= 0:
            return float("inf"), float("inf")
        a = self.sigma * sqrt(2 * np.log(self.A / self.w_inhib)) if self.A > self.w_inhib else 0.0
        return self.W_integral(a), a

    def bump_widths(self, h_paper: float, s: float = 0.0) -> list[float]:
        """Widths a with W(a) = h_paper - s (Erlhagen 2014 Eq 8 for a flat input s; h_paper =
        -h > 0): Amari's two solutions a1 < a2 when W_m > h, of which a2 is the stable bump."""
        wm, am = self.W_max()
        target = h_paper - s
        if target > wm:
            return []
        out = []
        for lo, hi in ((0.0, am), (am, 50 * self.sigma + am)):
            flo, fhi = self.W_integral(lo) - target, self.W_integral(hi) - target
            if flo * fhi > 0:
                continue
            for _ in range(80):
                mid = (lo + hi) / 2
                fm = self.W_integral(mid) - target
                if flo * fm <= 0:
                    hi, fhi = mid, fm
                else:
                    lo, flo = mid, fm
            out.append((lo + hi) / 2)
        return out

    def lattice_bump_band(self, h_paper: float, n_max: int = 2000) -> tuple[int, int] | None:
        """Widths m (neurons) of the self-sustained bumps a step-output field of unit spacing
        holds: its edge neuron stays excited, sum_{j<m} w(j) >= h, and its outer neighbour
        stays below, sum_{1<=j<=m} w(j) < h (the lattice form of Erlhagen 2014 Eq 7). Amari's stable
        continuum width a2 lies in or next to this band; the band's width, about
        (A + w_inhib) / w_inhib neurons, is the lattice's pinning."""
        w = self.w(np.arange(n_max + 1))
        inner = np.cumsum(w[:-1])          # m = 1..n_max: sum_{j=0}^{m-1}
        outer = np.cumsum(w[1:])           # sum_{j=1}^{m}
        ok = np.nonzero((inner >= h_paper) & (outer < h_paper))[0] + 1
        ok = ok[ok > 1]
        return (int(ok.min()), int(ok.max())) if len(ok) else None
