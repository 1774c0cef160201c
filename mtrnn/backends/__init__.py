"""The MTRNN's numerics behind one interface: the training pass (the KL loss of Arie et al.
2011 Eq 6 and its gradients, Eq 8-10) and the initial-state gradient that planning and
recognition descend (Sec 2.2.5), with two backends.

- ``torch`` (`mtrnn.backends.torch_backend`): autograd through `MTRNN.step`, the one written
  definition of the dynamics (Eq 3-5). Any device torch supports, float32 and float64.
- ``numba`` (`mtrnn.backends.numba_backend`): the CPU fast path, hand-written backward passes
  (`mtrnn.bptt` with the compiled loops of `mtrnn.kernels`; the IS gradient in torch ops).
  `tests/test_backends.py` checks it against the torch backend: same loss, same gradients.

``auto`` picks the fastest for the device: numba on CPU, torch elsewhere (measured in
`bench/bench_mtrnn.py`). A backend is a module-level object with

    training_pass(model, q, mask, actions, mode, shards=1, inputs=None) -> TrainingPass
        a context manager; calling it with an open ratio r (and the epoch, which picks one of
        the noisy input variants `inputs` (K, B, T, N) where given; the targets stay q) runs
        one epoch's pass and returns (loss per sequence, MSE per unmasked unit and step,
        {parameter name: gradient});
    is_grad(model, is_values, mode, x0, steps, loss_fn) -> (loss, dE/dIS, history)
        closed-loop imagery from IS rows and the gradient of loss_fn's loss on it with
        respect to those rows only; loss_fn(y_o (T, B, N)) -> (loss (B,), dE/dy_o).
"""

from __future__ import annotations

import torch

NAMES = ("auto", "torch", "numba")


def device_problems(key: str, device: str) -> list[str]:
    """Why `device` cannot be used here (an unknown name, or CUDA without a GPU)."""
    try:
        d = torch.device(device)
    except (RuntimeError, TypeError):
        return [f"{key} {device!r} is not a torch device (cpu, cuda, cuda:1, mps, ...)"]
    if d.type == "cuda" and not torch.cuda.is_available():
        return [f"{key} {device!r}: no CUDA device on this machine (use {key.split('.')[-1]}"
                "=cpu)"]
    if d.type == "mps" and not torch.backends.mps.is_available():
        return [f"{key} {device!r}: no MPS device on this machine"]
    return []


def backend_problems(key: str, name: str, device: str) -> list[str]:
    if name not in NAMES:
        return [f"{key} must be one of {', '.join(NAMES)}, got {name!r}"]
    if name == "numba" and not device_problems("device", device) \
            and torch.device(device).type != "cpu":
        return [f"{key} numba runs on the CPU only; device is {device!r} (use {key}=torch or "
                "auto)"]
    return []


def resolve(name: str = "auto", device: str | torch.device = "cpu") -> str:
    """The backend `name` stands for on `device`: auto is numba on the CPU, torch elsewhere."""
    if name not in NAMES:
        raise ValueError(f"backend must be one of {', '.join(NAMES)}, got {name!r}")
    if name == "auto":
        return "numba" if torch.device(device).type == "cpu" else "torch"
    return name


def get(name: str = "auto", device: str | torch.device = "cpu"):
    """The backend module for `name` on `device` (see the module docstring)."""
    name = resolve(name, device)
    if name == "numba":
        if torch.device(device).type != "cpu":
            raise ValueError(f"the numba backend runs on the CPU only, not {device}")
        from mtrnn.backends import numba_backend
        return numba_backend
    from mtrnn.backends import torch_backend
    return torch_backend


def loss_and_grads(model, q, mask, actions, mode, open_ratio: float = 1.0,
                   backend: str = "auto") -> tuple[float, float, dict[str, torch.Tensor]]:
    """One pass over a batch on the model's device: (loss per sequence, MSE, gradients)."""
    b = get(backend, next(model.parameters()).device)
    with b.training_pass(model, q, mask, actions, mode) as run:
        return run(open_ratio)
