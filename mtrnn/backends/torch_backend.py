"""The torch backend: autograd through `MTRNN.step` (Arie et al. 2011 Eq 3-5), the reference
every other backend is checked against. Runs wherever the model's tensors are (CPU, CUDA,
...), in their dtype (float32 or float64).

The training pass unrolls the batch with the IO input x(t) = r q(t) + (1 - r) y_o(t) (r: the
open ratio; 1 is the paper's open loop), sums the KL loss of Eq 6 over steps t >= 1 and the
unmasked IO units, and lets autograd do Eq 8-10.
"""

from __future__ import annotations

import torch

from mtrnn.backends.sums import Result, normalise

name = "torch"
EPS = 1e-12


def rollout(model, q: torch.Tensor, actions: torch.Tensor, mode: torch.Tensor,
            open_ratio: float) -> torch.Tensor:
    """y_o (B, T, N) of the batch with the mixed input; y_o[:, 0] = q[:, 0]."""
    state = model.init_state(model.IS[actions], mode)
    x, ys, w = q[:, 0], [q[:, 0]], model.masked_weights()
    r = float(open_ratio)
    for t in range(q.shape[1] - 1):
        state, y = model.step(state, x, w)
        ys.append(y)
        x = q[:, t + 1] if r == 1 else r * q[:, t + 1] + (1 - r) * y
    return torch.stack(ys, 1)


def kl_loss(q: torch.Tensor, mask: torch.Tensor, y: torch.Tensor,
            dims: tuple[int, ...] | None = None) -> torch.Tensor:
    """Eq 6 summed over steps t >= 1 and unmasked IO units, and over every sequence (or only
    over `dims` of the (B, T, N) arrays, e.g. (1, 2) for one sum per sequence)."""
    q, mask, y = q[:, 1:], mask[:, 1:], y[:, 1:]
    kl = mask * q * (torch.log(q + EPS) - torch.log(y + EPS))
    return kl.sum() if dims is None else kl.sum(dims)


class TrainingPass:
    """The batch on the model's device and dtype; each call is one epoch's forward and
    backward: (loss per sequence, MSE per unmasked unit and step, gradients by name)."""

    def __init__(self, model, q, mask, actions, mode, shards: int = 1, inputs=None):
        if shards != 1:
            raise ValueError(f"the torch backend runs the batch whole (shards 1), got {shards}")
        p = next(model.parameters())
        self.model = model
        self.q, self.mask = q.to(p), mask.to(p)
        self.inputs = None if inputs is None else inputs.to(p)
        self.mode = mode.to(p)
        self.actions = actions.to(p.device)
        self.n_targets = float(self.mask[:, 1:].sum())

    def __call__(self, open_ratio: float = 1.0, epoch: int = 0,
                 ) -> tuple[float, float, dict[str, torch.Tensor]]:
        return normalise(self.sums(open_ratio, epoch))

    def sums(self, open_ratio: float = 1.0, epoch: int = 0) -> Result:
        """One epoch's sums over the rows: KL loss, squared error, and the loss's gradients
        (what `mtrnn.distributed` adds across ranks). The input is the clean codes, or with
        noisy variants the one `epoch` picks; the targets are the clean codes."""
        named = list(self.model.named_parameters())
        q_in = self.q if self.inputs is None else self.inputs[epoch % len(self.inputs)]
        with torch.enable_grad():
            y = rollout(self.model, q_in, self.actions, self.mode, open_ratio)
            loss = kl_loss(self.q, self.mask, y)
            grads = torch.autograd.grad(loss, [p for _, p in named], allow_unused=True)
        with torch.no_grad():
            sq = ((self.mask[:, 1:] * (y[:, 1:] - self.q[:, 1:])) ** 2).sum()
        out = {n: (torch.zeros_like(p) if g is None else g)
               for (n, p), g in zip(named, grads, strict=True)}
        return Result(kl=float(loss.detach()), sq_err=float(sq), n_targets=self.n_targets,
                      rows=self.q.shape[0], grads=out)

    def close(self) -> None:
        pass

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def training_pass(model, q, mask, actions, mode, shards: int = 1, inputs=None) -> TrainingPass:
    return TrainingPass(model, q, mask, actions, mode, shards, inputs)


def is_grad(model, is_values: torch.Tensor, mode: torch.Tensor, x0: torch.Tensor, steps: int,
            loss_fn) -> tuple[torch.Tensor, torch.Tensor, dict]:
    """Closed-loop imagery from IS rows (B, n_is) and dE/dIS by autograd (weights frozen).
    Returns (loss (B,), dE/dIS (B, n_is), {"y_o": (B, T, N), "y_c": (B, T, C)})."""
    p = next(model.parameters())
    z = is_values.detach().to(p).requires_grad_(True)
    with torch.enable_grad():
        out = model.closed_loop(z, mode.to(p), x0.to(p), steps)
        y = out["y_o"].transpose(0, 1)                     # (T, B, N), as loss_fn takes it
        loss, dy = loss_fn(y.detach())
        (g,) = torch.autograd.grad(y, z, grad_outputs=dy.to(y))
    return loss, g, {"y_o": out["y_o"].detach(), "y_c": out["y_c"].detach()}
