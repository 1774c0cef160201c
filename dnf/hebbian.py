"""Hebbian couplings and memory traces (Sandamirskaya et al., NARLE, Eq 2):

    tau_l dW(x, y)/dt = eps(t) (-W(x, y) + f(u1(x)) f(u2(y)))

W are graded neuron-level weights from field u1 to field u2 (u2 gets `weight` x sum_x f(u1(x))
W(x, y)); eps(t) is the learning window, 1 while the architecture opens it (`window`: always,
never, while a population FIELD.pop is suprathreshold, or while any neuron of a FIELD is, e.g.
a condition-of-satisfaction node) and 0 otherwise, so outside the window W stays exactly as
it is. `window: target` opens it per target neuron, eps(y) = 1 where u2(y) is suprathreshold
(our choice for learning from a sequence of events: the weights onto one event's neurons learn
while it is on, and the weights onto the others are not decayed by its window, which a global
eps would do). A memory trace (preshape) is the same rule on one field feeding back into it: the
diagonal of Eq 2 with u1 = u2 = u, tau_l dP(x)/dt = eps (-P(x) + f(u(x))^2), and u gets
`weight` x P(x).

Euler steps of the architecture's dt: W(n+1) = (1 - r) W(n) + r f1 f2 with r = eps dt / tau_l,
from the outputs at the state the step starts from (the fields' own update order), so with
eps = 1 and fixed outputs W(n) = ab + (W0 - ab) (1 - dt/tau_l)^n, the Euler form of
ab + (W0 - ab) exp(-t / tau_l).

    weights:
      - {source: u1, target: u2, weight: 6.0, learn: {tau: 50, window: cos.done}}
    traces:
      - {field: u, weight: 2.0, learn: {tau: 200, window: always}}
"""

from __future__ import annotations

from dataclasses import dataclass
from dataclasses import field as dataclass_field

import torch


@dataclass
class LearnConfig:
    tau: float = 100.0       # the learning time scale tau_l
    window: str = "always"   # always | never | target | FIELD.pop | FIELD: when eps(t) = 1


@dataclass
class WeightsConfig:
    source: str = ""
    target: str = ""
    weight: float = 1.0               # scale of the input W gives the target
    init: float = 0.0                 # W(0) everywhere (or a loaded state: load_learned)
    frozen: bool = False              # fixed weights: no learning rule allowed
    learn: LearnConfig | None = dataclass_field(default_factory=LearnConfig)


@dataclass
class TraceConfig:
    field: str = ""                   # the field the trace feeds back into
    weight: float = 1.0
    init: float = 0.0
    learn: LearnConfig = dataclass_field(default_factory=LearnConfig)


def hebbian_(W: torch.Tensor, pre: torch.Tensor, post: torch.Tensor,
             rate: float | torch.Tensor) -> None:
    """One Euler step of Eq 2 in place, rate = eps dt / tau_l: W <- (1 - rate) W + rate
    pre (x) post; a 1-D W (memory traces) is the diagonal, W <- W + rate (pre * post - W),
    with a rate per neuron (0 where a trace's window is closed or there is no trace); a 2-D W
    with a rate per target neuron (`window: target`) is W(:, y) <- (1 - rate_y) W(:, y) +
    rate_y pre post_y."""
    if W.dim() == 1:
        W.addcmul_(rate, pre * post - W)
    elif isinstance(rate, torch.Tensor):
        W.mul_(1 - rate).addr_(pre, post * rate)
    else:
        W.addr_(pre, post, beta=1 - rate, alpha=rate)


def learn_problems(where: str, learn: LearnConfig | None, window_problem) -> list[str]:
    """A learning rule's problems; `window_problem(ref)` checks a FIELD or FIELD.pop."""
    if learn is None:
        return []
    p = []
    if not learn.tau > 0:
        p.append(f"{where}: learn.tau must be > 0, got {learn.tau}")
    if learn.window not in ("always", "never", "target"):
        problem = window_problem(learn.window)
        if problem:
            p.append(f"{where}: learn.window {problem}")
    return p
