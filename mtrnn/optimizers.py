"""The optimizers of training, recognition and planning: Adam (Kingma & Ba 2015, Algorithm 1),
the paper's plain gradient descent (Arie et al. 2011 Eq 7, 10) and the global gradient-norm clip.

They give the numbers of `torch.optim.Adam` (foreach or not; no weight decay, no amsgrad),
`torch.optim.SGD` (no momentum) and `torch.nn.utils.clip_grad_norm_` to the last bit — the same
tensor ops in the same order, so a run gives the same weights as with those — but without
`torch.optim`, whose first optimizer imports `torch._dynamo` (1.7 s of every `train.py` and
`plan.py` run) and whose step costs ~1.7 ms of Python around 0.5 ms of arithmetic at the
paper's sizes (a sixth of a training epoch). The interface is the part of `torch.optim` our
code uses: `param_groups` (dicts with `params` and `lr`), `state` (per parameter `step`,
`exp_avg`, `exp_avg_sq`, the names checkpoints store) and `step()`.

A parameter whose `.grad` is None is one whose gradient is structurally zero (a weight whose
connectivity mask is all zero): Adam advances its step count and leaves its moments and value
as a zero gradient would — exactly, with no arithmetic — and the clip counts its norm as 0.
"""

from __future__ import annotations

import torch


def _groups(params, lr: float) -> list[dict]:
    params = list(params)
    if params and isinstance(params[0], dict):
        return [{"params": list(g["params"]), "lr": float(g.get("lr", lr))} for g in params]
    return [{"params": params, "lr": float(lr)}]


class SGD:
    """theta <- theta - lr * grad (Eq 7, 10 of the paper with its learning rate)."""

    def __init__(self, params, lr: float):
        self.param_groups = _groups(params, lr)
        self.state: dict = {}

    @torch.no_grad()
    def step(self) -> None:
        for g in self.param_groups:
            for p in g["params"]:
                if p.grad is not None:
                    p.add_(p.grad, alpha=-g["lr"])


class Adam:
    """Adam with bias-corrected moments (Kingma & Ba 2015, Algorithm 1):
    m <- lerp(m, g, 1 - b1); v <- b2 v + (1 - b2) g^2;
    theta <- theta - lr / (1 - b1^t) * m / (sqrt(v) / sqrt(1 - b2^t) + eps)."""

    def __init__(self, params, lr: float = 1e-3, betas: tuple[float, float] = (0.9, 0.999),
                 eps: float = 1e-8):
        self.param_groups = _groups(params, lr)
        self.betas = (float(betas[0]), float(betas[1]))
        self.eps = float(eps)
        self.state: dict = {}
        self._one = torch.tensor(1.0)

    def _state(self, p: torch.Tensor) -> dict:
        s = self.state.get(p)
        if not s:
            s = self.state[p] = {"step": torch.tensor(0.0),
                                 "exp_avg": torch.zeros_like(p),
                                 "exp_avg_sq": torch.zeros_like(p)}
        return s

    @torch.no_grad()
    def step(self) -> None:
        b1, b2 = self.betas
        for g in self.param_groups:
            states = [self._state(p) for p in g["params"]]
            torch._foreach_add_([s["step"] for s in states], self._one, alpha=1.0)
            live = [(p, s) for p, s in zip(g["params"], states, strict=True)
                    if p.grad is not None]
            if not live:
                continue
            params = [p for p, _ in live]
            grads = [p.grad for p, _ in live]
            m = [s["exp_avg"] for _, s in live]
            v = [s["exp_avg_sq"] for _, s in live]
            torch._foreach_lerp_(m, grads, 1 - b1)
            torch._foreach_mul_(v, b2)
            torch._foreach_addcmul_(v, grads, grads, 1 - b2)
            steps = [s["step"].item() for _, s in live]
            step_size = [(g["lr"] / (1 - b1**t)) * -1 for t in steps]
            denom = torch._foreach_sqrt(v)
            torch._foreach_div_(denom, [(1 - b2**t) ** 0.5 for t in steps])
            torch._foreach_add_(denom, self.eps)
            torch._foreach_addcdiv_(params, m, denom, step_size)


@torch.no_grad()
def clip_grad_norm_(params: list[torch.Tensor], max_norm: float) -> torch.Tensor:
    """Scale the gradients so that their global 2-norm is at most max_norm (the norm of the
    per-parameter norms, as `torch.nn.utils.clip_grad_norm_`); returns the norm before."""
    grads = [p.grad for p in params if p.grad is not None]
    if not grads:
        return torch.tensor(0.0)
    norms = iter(torch._foreach_norm(grads, 2))
    total = torch.linalg.vector_norm(torch.stack(
        [next(norms) if p.grad is not None else grads[0].new_zeros(()) for p in params]), 2)
    coef = torch.clamp(float(max_norm) / (total + 1e-6), max=1.0)
    torch._foreach_mul_(grads, coef)
    return total
