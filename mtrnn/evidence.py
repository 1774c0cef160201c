"""Online evidence for each learned intention while a demonstrator acts (Arie et al. 2011
Sec 2.2.5, 3.2.2: the IS is shared by the robot's own and the demonstrator's sequences of an
action, so the network that generates an action also predicts it when someone else does it —
the mirror mechanism).

Every learned intention runs its own copy of the MTRNN in demonstrator mode (mode units at
-100) from its learned IS, all as one batch, fed what the robot perceives. After each control
step each copy's prediction of that step is scored by the KL divergence of Eq 6 between the
perceived codes and the predicted ones, over the Vd and Vv groups (the P group is the robot's
own still posture in demonstrator mode and carries no target, as in training). The evidence
is the cumulative KL of each intention, NLL_a(t) = sum_{s<=t} KL_a(s) (in nats); the posterior is
softmax(-NLL / `temperature`).

Novelty, two tests:
- a novel composition of learned primitives (the paper's RL before imitation) is explained
  better by switching once mid-way from an intention a to an intention b whose composition
  (a's first primitive, b's second) has not been learned, than by any one intention: the switch
  gain G(t) = min_a NLL_a(t) - min_{s<=t, (a, b) novel} [NLL_a(s) + NLL_b(t) - NLL_b(s)] (kept
  online in O(A^2) per step) exceeds `switch_nats`. Only such pairs count: a switch between
  intentions whose composition is learned (R K, then U K) is an ambiguity of one primitive,
  not a novelty, and once every composition is learned there is nothing novel to compose;
- a movement no learned primitive explains makes large errors whatever the intention: the best
  intention's step KL, averaged over the last `window` steps, exceeds `unexplained_nats`.

Measured on the demonstrator sequences of the shipped views and of new views -25, -10, +10, +25
deg, on three models (two first models trained on different CPUs, one after imitation): the
lowest NLL names every learned action's sequence at its end, and R vs U by the end of the first
primitive; the switch gain of the learned actions' sequences is at most 9.0 nats, of the
unlearned RL at least 26.2; the windowed error of the learned actions at most 2.2 nats per
step (6.9 at block offsets of +-1, +-2 cm, where no demonstrator was recorded; the unlearned
RL there 11). A step costs
~1 ms for four intentions on one core (`bench/bench_selector.py`).

Where a modality is hidden (occlusion), that group's input is the copy's own prediction (closed
loop, as in mental simulation) and it does not count in the KL. `run` returns the whole history;
every reading (labels, decision times, novelty) is a function of it.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import torch

from mtrnn.brain import Brain
from mtrnn.data import MODALITIES
from mtrnn.threads import torch_threads

EPS = 1e-12


@dataclass
class EvidenceConfig:
    open_ratio: float = 1.0     # share of the perceived code in each copy's input (1: open loop)
    temperature: float = 10.0   # nats: posterior = softmax(-NLL / temperature)
    switch_nats: float = 15.0       # switch gain above which it is a novel composition
    window: int = 10                # steps over which the unexplained-movement test averages
    unexplained_nats: float = 8.0   # best intention's mean step KL above which none explains

    def validate(self, where: str = "evidence") -> list[str]:
        p = []
        if not 0 <= self.open_ratio <= 1:
            p.append(f"{where}.open_ratio must be in [0, 1], got {self.open_ratio}")
        if not self.temperature > 0:
            p.append(f"{where}.temperature must be > 0, got {self.temperature}")
        if not 1 <= self.window <= 200:
            p.append(f"{where}.window must be in 1..200, got {self.window}")
        for k in ("switch_nats", "unexplained_nats"):
            if not getattr(self, k) > 0:
                p.append(f"{where}.{k} must be > 0, got {getattr(self, k)}")
        return p


@dataclass
class Reading:
    """The evidence after one control step."""
    t: int
    step_kl: np.ndarray      # (A,) this step's KL of each intention
    nll: np.ndarray          # (A,) cumulative
    posterior: np.ndarray    # (A,)
    switch_gain: float       # nats a one-switch explanation beats the best single intention
    unexplained: float       # best intention's windowed mean step KL
    novel: bool
    best: str


@dataclass
class History:
    """A run of the evidence: arrays over the steps scored (step 1 on)."""
    actions: list[str]
    step_kl: np.ndarray                   # (T, A)
    nll: np.ndarray                       # (T, A)
    posterior: np.ndarray                 # (T, A)
    switch_gain: np.ndarray               # (T,)
    unexplained: np.ndarray               # (T,)
    cfg: EvidenceConfig = field(default_factory=EvidenceConfig)

    @property
    def novel(self) -> np.ndarray:
        """(T,) bool: novel at each step (either test)."""
        return (self.switch_gain > self.cfg.switch_nats) | \
            (self.unexplained > self.cfg.unexplained_nats)

    @property
    def label(self) -> str:
        """The intention with the lowest NLL at the end, or "novel" if the observation was
        novel at any step (no learned intention explains it)."""
        return "novel" if self.ever_novel else self.actions[int(self.nll[-1].argmin())]

    @property
    def ever_novel(self) -> bool:
        return bool(self.novel.any())

    def first_novel(self) -> int | None:
        """The first step (1 = the first scored) at which it was novel, or None."""
        idx = np.nonzero(self.novel)[0]
        return int(idx[0]) + 1 if len(idx) else None

    def primitive_posterior(self, half: int) -> dict[str, np.ndarray]:
        """`primitive_posterior` over time: (T,) per primitive."""
        return primitive_posterior(self.posterior.T, self.actions, half)

    def to_dict(self) -> dict:
        return {"actions": self.actions, "step_kl": self.step_kl.round(5).tolist(),
                "nll": self.nll.round(4).tolist(), "posterior": self.posterior.round(5).tolist(),
                "switch_gain": self.switch_gain.round(4).tolist(),
                "unexplained": self.unexplained.round(5).tolist(), "label": self.label}


class IntentionEvidence:
    """The running evidence: `reset()`, then `observe(P, Vd, Vv)` after every control step."""

    def __init__(self, brain: Brain, cfg: EvidenceConfig | None = None):
        self.brain, self.cfg = brain, cfg or EvidenceConfig()
        problems = self.cfg.validate()
        if problems:
            raise ValueError("; ".join(problems))
        self.actions = list(brain.actions)
        sizes, s = brain.sizes, 0
        self.groups = {}
        for k, n in zip(MODALITIES, sizes, strict=True):
            self.groups[k] = slice(s, s + n)
            s += n
        self.reset()

    def reset(self) -> None:
        m, dt = self.brain.model, self.brain.dtype
        A = len(self.actions)
        self.state = m.init_state(m.IS.detach().to(dt), -torch.ones(A, dtype=dt))
        self.y: torch.Tensor | None = None      # each copy's prediction of the next step
        self.t = 0
        self.nll = np.zeros(A)
        # min over s <= t of (NLL_a(s) - NLL_b(s)) per (a, b): the switch gain's running part;
        # only the pairs whose composition (a's first primitive, b's second) is unlearned
        self.switch_from = np.zeros((A, A))
        names = set(self.actions)
        self.novel_pair = np.array([[len(a) == 2 and len(b) == 2 and a[0] + b[1] not in names
                                     for b in self.actions] for a in self.actions])
        self.kl_hist: list[np.ndarray] = []
        self.nll_hist: list[np.ndarray] = []
        self.post_hist: list[np.ndarray] = []
        self.gain_hist: list[float] = []
        self.unexplained_hist: list[float] = []

    @torch.no_grad()
    def observe(self, P, Vd, Vv, hidden: tuple[str, ...] = ()) -> Reading | None:
        """Score the copies' predictions of this step against what is perceived, then step
        them on it. None at the first step (nothing predicted it yet)."""
        with torch_threads(1):
            return self._observe(P, Vd, Vv, hidden)

    def _observe(self, P, Vd, Vv, hidden) -> Reading | None:
        brain, cfg = self.brain, self.cfg
        A = len(self.actions)
        x = brain.encode(np.asarray(P)[None], np.asarray(Vd)[None], np.asarray(Vv)[None])
        x = x.expand(A, -1).clone()
        reading = None
        if self.y is not None:
            for k in hidden:       # hidden: the copy's own prediction stands in for it
                x[:, self.groups[k]] = self.y[:, self.groups[k]]
            scored = [k for k in ("Vd", "Vv") if k not in hidden]
            kl = torch.zeros(A, dtype=torch.float64)
            for k in scored:
                g = self.groups[k]
                xs, ys = x[:, g].double(), self.y[:, g].double()
                kl += (xs * (torch.log(xs + EPS) - torch.log(ys + EPS))).sum(-1)
            kl = kl.numpy()
            self.t += 1
            self.nll = self.nll + kl
            best = self.nll.min()
            self.switch_from = np.minimum(self.switch_from, self.nll[:, None] - self.nll[None])
            two = (self.nll[None] + self.switch_from)[self.novel_pair]
            gain = float(best - two.min()) if two.size else 0.0
            post = np.exp(-(self.nll - best) / cfg.temperature)
            post /= post.sum()
            self.kl_hist.append(kl)
            self.nll_hist.append(self.nll.copy())
            self.post_hist.append(post)
            w = float(np.array(self.kl_hist[-cfg.window:]).min(1).mean()) if scored else 0.0
            self.gain_hist.append(gain)
            self.unexplained_hist.append(w)
            novel = gain > cfg.switch_nats or w > cfg.unexplained_nats
            reading = Reading(self.t, kl, self.nll.copy(), post, gain, w, novel,
                              self.actions[int(self.nll.argmin())])
            xin = cfg.open_ratio * x + (1 - cfg.open_ratio) * self.y
        else:
            xin = x
        self.state, self.y = brain.model.step(self.state, xin)
        return reading

    def history(self) -> History:
        A = len(self.actions)

        def arr(h):
            return np.array(h) if h else np.zeros((0, A))
        return History(self.actions, arr(self.kl_hist), arr(self.nll_hist),
                       arr(self.post_hist), np.array(self.gain_hist),
                       np.array(self.unexplained_hist), self.cfg)


def primitive_posterior(posterior, actions: list[str], half: int) -> dict:
    """Evidence for each first (half 0) or second (half 1) primitive: the posterior summed over
    the intentions that have it (`posterior` indexed by intention first)."""
    out: dict = {}
    for p, a in zip(posterior, actions, strict=True):
        out[a[half]] = out.get(a[half], 0) + p
    return out


def run(brain: Brain, P: np.ndarray, Vd: np.ndarray, Vv: np.ndarray,
        cfg: EvidenceConfig | None = None, hidden: dict[int, tuple[str, ...]] | None = None,
        ) -> History:
    """The evidence over a recorded sequence (T, dim) arrays, as `IntentionEvidence` builds it
    online; `hidden` maps a step to the modalities hidden at it."""
    ev = IntentionEvidence(brain, cfg)
    for t in range(len(P)):
        ev.observe(P[t], Vd[t], Vv[t], (hidden or {}).get(t, ()))
    return ev.history()
