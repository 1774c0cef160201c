"""A functional system (FS): the three formal neurons of NARLE's Fig 1 (Sandamirskaya et al.;
Komarov et al. 2010), each stepped by Eq 3-4,

    V_i = F(sum_j w_ij I_j) + sigma xi,      U_i = V_i if V_i > th else 0,

- the problem neuron N^p recognises the context the FS acts in: its stored state (input
  `match`, 0..1) while the motivation that owns the FS is on (`motivation`); both are needed;
- the action neuron N^a is kicked on by N^p, holds itself on by its collateral w_a after the
  problem is gone, and is shut off by the goal neuron (w_s) or, when it has been on longer than
  the action's expected duration tau, by its own delayed collateral w_f: the failure signal;
- the goal neuron N^g recognises the target state (input `goal`).

F(x) = 1 / (1 + exp(-beta (x - x0))); xi is seeded Gaussian noise. The sensory neurons N^p and
N^g respond to the inputs of the same step, the action neuron to the neurons' outputs of the
step before (its delayed collateral: N^a's output tau + 1 steps before), so: the action is on one
step after the problem appears, off one step after the goal does, and without a goal it stops
at t_on + tau + 1 and flags a failure (`tests/test_functional_systems.py`).

The paper gives no values; ours (FSConfig) make each neuron's on state a stable fixed point
(N^a alone: U = F(w_a U) has a fixed point near 1) and each off switch decisive.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass

import numpy as np


@dataclass
class FSConfig:
    tau: int = 20            # expected duration of the action (steps) before the failure
    w_p: float = 1.0         # N^p -> N^a
    w_a: float = 1.5         # N^a -> N^a, the self-sustaining collateral
    w_f: float = -3.0        # N^a -> N^a, delayed by tau: the failure collateral
    w_s: float = -3.0        # N^g -> N^a, the goal's stop
    w_state: float = 0.5     # state match -> N^p
    w_motivation: float = 0.5  # the motivation's pre-activation of N^p
    w_goal: float = 1.0      # goal match -> N^g
    beta: float = 8.0        # F's slope
    x0: float = 0.75         # F's midpoint: one of N^p's two inputs alone stays below th
    th: float = 0.5          # Eq 4's threshold
    sigma: float = 0.0       # noise std (Eq 3's sigma)

    def validate(self, where: str = "fs") -> list[str]:
        p = []
        if not (isinstance(self.tau, int) and self.tau >= 1):
            p.append(f"{where}.tau must be an integer >= 1, got {self.tau!r}")
        for k in ("beta", "th"):
            if not getattr(self, k) > 0:
                p.append(f"{where}.{k} must be > 0, got {getattr(self, k)}")
        if self.sigma < 0:
            p.append(f"{where}.sigma must be >= 0, got {self.sigma}")
        return p


def F(x: float, cfg: FSConfig) -> float:
    return 1.0 / (1.0 + math.exp(-cfg.beta * (x - cfg.x0)))


def threshold(v: float, cfg: FSConfig) -> float:
    """Eq 4."""
    return v if v > cfg.th else 0.0


class FunctionalSystem:
    """One FS: its stored problem state, the action it runs, the goal state it expects, and its
    three neurons. `step` advances them one step; `kick`, `failed` and `done` report."""

    def __init__(self, cfg: FSConfig, problem, action, goal=None,
                 rng: np.random.Generator | None = None):
        self.cfg, self.problem, self.action, self.goal = cfg, problem, action, goal
        self.rng = rng or np.random.default_rng(0)
        self.reset()

    def reset(self) -> None:
        self.U_p = self.U_a = self.U_g = 0.0
        self._past = deque([0.0] * (self.cfg.tau + 1), maxlen=self.cfg.tau + 1)
        self.failed = False       # N^a went off without the goal: the last run failed
        self.done = False         # N^a went off by the goal
        self.t = 0
        self.t_on: int | None = None

    @property
    def on(self) -> bool:
        return self.U_a > 0

    def _noise(self) -> float:
        return self.cfg.sigma * float(self.rng.standard_normal()) if self.cfg.sigma else 0.0

    def step(self, match: float, goal: float, motivation: float = 1.0) -> None:
        """One step of Eq 3-4 with this step's inputs: how well the state matches the stored
        problem (0..1), the goal, and the motivation's activity."""
        c = self.cfg
        was_on, delayed, U_p, U_g = self.on, self._past[0], self.U_p, self.U_g
        a_in = c.w_p * U_p + c.w_a * self.U_a + c.w_f * delayed + c.w_s * U_g
        self.U_a = threshold(F(a_in, c) + self._noise(), c)
        self.U_p = threshold(F(c.w_state * match + c.w_motivation * motivation, c)
                             + self._noise(), c)
        self.U_g = threshold(F(c.w_goal * goal, c) + self._noise(), c) if goal > 0 else 0.0
        self._past.append(self.U_a)
        self.t += 1
        if self.on and not was_on:
            self.t_on, self.failed, self.done = self.t, False, False
        elif was_on and not self.on:
            self.done = U_g > 0
            self.failed = not self.done
