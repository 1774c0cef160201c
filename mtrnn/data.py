"""Teaching sequences as MTRNN training tensors: TPM codes, loss masks, action and mode labels.

Each sequence becomes q (T, 280) = [P code | Vd code | Vv code] from the three TPMs (Eq 1). The
loss mask drops step 0 (nothing predicts it), the steps before a sequence's `loss_from` (a
practised run's first half: `mtrnn.practice`), padding past a sequence's end, and the P group of
demonstrator sequences, which carry no proprioceptive target (Arie et al. 2011 Sec 2.2.4).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
import torch

from robots.demos import Demo
from tpm.som import SOM

MODALITIES = ("P", "Vd", "Vv")


def action_steps(demos: list[Demo], action: str) -> int:
    """How long an action runs: the mean length of its sequences in `demos`, rounded."""
    return int(round(np.mean([d.steps for d in demos if d.action == action])))


@dataclass
class Batch:
    q: torch.Tensor        # (B, T, N) TPM codes, zero past each sequence's end
    mask: torch.Tensor     # (B, T, N) 1 where the loss counts
    actions: torch.Tensor  # (B,) index into the action list
    mode: torch.Tensor     # (B,) +1 self, -1 demonstrator
    lengths: torch.Tensor  # (B,)
    names: list[str]
    # (K, B, T, N) noisy codes the training input cycles through, epoch by epoch (the targets
    # stay q); None: the input is q (`with_input_noise`)
    inputs: torch.Tensor | None = None


def encode(maps: dict[str, SOM], P, Vd, Vv) -> torch.Tensor:
    """(T, dim) sensor arrays -> (T, 280) concatenated codes."""
    parts = [maps[k].encode(torch.as_tensor(np.asarray(x), dtype=torch.float64))
             for k, x in zip(MODALITIES, (P, Vd, Vv), strict=True)]
    return torch.cat(parts, -1)


def decode(maps: dict[str, SOM], y: torch.Tensor, sizes: tuple[int, ...]) -> dict:
    """(..., 280) activations -> {"P": (..., 8), "Vd": (..., 2), "Vv": (..., 192)} (Eq 2)."""
    out, s = {}, 0
    for k, n in zip(MODALITIES, sizes, strict=True):
        out[k] = maps[k].decode(y[..., s:s + n])
        s += n
    return out


#: The readings `with_input_noise` can perturb: the simulator's noisy sensors.
NOISY = ("P", "Vd")


def with_input_noise(batch: Batch, demos: list[Demo], maps: dict[str, SOM], sigma: float,
                     variants: int, seed: int, on: tuple[str, ...] = NOISY) -> Batch:
    """`batch` with `variants` noisy copies of its codes as the training input: Gaussian noise
    of std `sigma` on the readings named in `on` (P and Vd: scaled units, as the simulator's
    sensor noise, `robots.env.EnvConfig.obs_noise`), clipped to [0, 1] as the encoders report,
    and encoded again by the TPMs (Eq 1); Vv and the padding as in `batch`. The targets stay
    the clean codes: the network learns to predict the taught course from readings as noisy as
    those it acts on (docs/results.md, *Noise on the training input*). `demos` are the batch's,
    in its order."""
    if [d.file for d in demos] != batch.names:
        raise ValueError("with_input_noise: the demos are not the batch's, in its order")
    bad = sorted(set(on) - set(NOISY))
    if bad:
        raise ValueError(f"with_input_noise: no noise on {bad}; the noisy readings are {NOISY}")
    rng = np.random.default_rng(seed)
    out = batch.q.unsqueeze(0).repeat(variants, 1, 1, 1)
    for k in range(variants):
        for i, d in enumerate(demos):
            clean = {"P": d.P, "Vd": d.Vd}
            # both readings draw, so a variant's P noise does not depend on `on`
            noisy = {m: x + rng.normal(0, sigma, x.shape) for m, x in clean.items()}
            P, Vd = (np.clip(noisy[m], 0, 1) if m in on else clean[m] for m in NOISY)
            out[k, i, :d.steps] = encode(maps, P, Vd, d.Vv)
    return replace(batch, inputs=out)


def make_batch(demos: list[Demo], maps: dict[str, SOM], actions: list[str]) -> Batch:
    sizes = [maps[k].size for k in MODALITIES]
    N, T = sum(sizes), max(d.steps for d in demos)
    B = len(demos)
    q = torch.zeros(B, T, N, dtype=torch.float64)
    mask = torch.zeros(B, T, N, dtype=torch.float64)
    for i, d in enumerate(demos):
        q[i, :d.steps] = encode(maps, d.P, d.Vd, d.Vv)
        mask[i, max(1, d.loss_from):d.steps] = 1
        if d.mode == "other":
            mask[i, :, :sizes[0]] = 0
    return Batch(q=q, mask=mask,
                 actions=torch.tensor([actions.index(d.action) for d in demos]),
                 mode=torch.tensor([1.0 if d.mode == "self" else -1.0 for d in demos],
                                   dtype=torch.float64),
                 lengths=torch.tensor([d.steps for d in demos]),
                 names=[d.file for d in demos])


def mse_by_modality(y: torch.Tensor, batch: Batch, sizes: tuple[int, ...]) -> dict[str, float]:
    """The paper's MSE (per unit per step, code space) split by TPM group."""
    out, s = {}, 0
    err = batch.mask * (y - batch.q) ** 2
    for k, n in zip(MODALITIES, sizes, strict=True):
        m = batch.mask[..., s:s + n]
        out[k] = float(err[..., s:s + n].sum() / m.sum().clamp_min(1))
        s += n
    return out
