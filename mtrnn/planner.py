"""Goal-directed planning by initial-state search (Arie et al. 2011 Sec 2.2.5, 3.2.3).

A goal is a distal sensory state (P, Vd, Vv) the simulator produces for it (`robots.goal`).
From an initial state (IS potentials) the network imagines in self mode by closed loop; at
every step t the distance to the goal is

    d(t) = sum over modalities k of w_k * mean_i (x_k,i(t) - g_k,i)^2,  x_k = decoded y_k (Eq 2)

and the step t* of minimum distance is the moment the plan reaches the goal. Its error d(t*) is
back-propagated through the imagery to the IS only (weights frozen) and the IS updated. Many
starts run as one batch. The paper used plain gradient descent, lr 0.2, 2000 iterations, on the
error at t* alone (`optim="sgd", lr=0.2, iterations=2000, softmin=0`); the default (Adam, lr
0.3, 40 iterations) finds the same plans in seconds. It first descends a soft minimum over
time, sum_t w_t d(t) with w = softmax(-d / T): near-minimal steps share the gradient, which
smooths the landscape; T falls linearly from `softmin` to 0 over the first 3/4 of the
iterations, and the last quarter refines the hard minimum (IIS map for `left`: 88 % of the 121
starts reach RL or UL, 57 % with the hard minimum throughout; see README). The reported
distance is always the hard minimum d(t*). Converged starts are labelled by the primitive
classifier and grouped into distinct plans; a start only counts as reaching the goal if its
distance is within `tolerance` (0.003: with the goal perceived through the TPMs, imagery of the
taught actions that reach `left` comes within 0.0006 of it, the others no closer than 0.007).
"""

from __future__ import annotations

import copy
import time
from dataclasses import dataclass, field

import numpy as np
import torch

from mtrnn import backends
from mtrnn.brain import Brain
from mtrnn.data import MODALITIES
from mtrnn.optimizers import SGD, Adam
from runio.checks import nonfinite


@dataclass
class PlannerConfig:
    starts: int = 32
    iterations: int = 40
    lr: float = 0.3
    optim: str = "adam"        # adam | sgd (the paper: sgd, lr 0.2, 2000 iterations)
    weights: dict[str, float] = field(default_factory=lambda: {"P": 1.0, "Vd": 1.0, "Vv": 1.0})
    tolerance: float = 0.003   # a plan reaches the goal when its min distance is below this
    min_step: int = 10         # the goal is looked for from this step of the imagery on
    softmin: float = 0.02      # initial temperature of the soft minimum over time; 0: hard min
    steps: int = 0             # imagery length; 0: the longest learned action
    seed: int = 0

    def validate(self, horizon: int | None = None) -> list[str]:
        """Every problem, each naming its key; with `horizon` (the imagery's default length,
        the longest learned action) also that the goal can be looked for within it."""
        p = [f"planner.{q}" for q in nonfinite(self)]
        if not 1 <= self.starts <= 4096:
            p.append(f"planner.starts must be in 1..4096, got {self.starts}")
        if not 0 <= self.iterations <= 100_000:
            p.append(f"planner.iterations must be in 0..100000, got {self.iterations}")
        if not 0 < self.lr <= 100:
            p.append(f"planner.lr must be in (0, 100], got {self.lr}")
        if self.softmin < 0:
            p.append(f"planner.softmin must be >= 0, got {self.softmin}")
        if self.optim not in ("adam", "sgd"):
            p.append(f"planner.optim must be adam or sgd, got {self.optim!r}")
        bad = set(self.weights) - set(MODALITIES)
        if bad:
            p.append(f"planner.weights has unknown modalities {sorted(bad)}; known {MODALITIES}")
        elif any(not w >= 0 for w in self.weights.values()) or not any(self.weights.values()):
            p.append(f"planner.weights must be >= 0, one at least > 0, got {self.weights}")
        if self.tolerance <= 0:
            p.append(f"planner.tolerance must be > 0, got {self.tolerance}")
        if self.steps < 0:
            p.append(f"planner.steps must be >= 0 (0: the longest learned action), got "
                     f"{self.steps}")
        if self.steps > 1000:
            p.append(f"planner.steps must be <= 1000, got {self.steps}")
        if self.seed < 0:
            p.append(f"planner.seed must be >= 0, got {self.seed}")
        length = self.steps or horizon
        if self.min_step < 0:
            p.append(f"planner.min_step must be >= 0, got {self.min_step}")
        elif length is not None and self.min_step >= length:
            p.append(f"planner.min_step {self.min_step} must be below the imagery's "
                     f"{length} steps" + ("" if self.steps else " (the longest learned action)"))
        return p


def goal_distance(brain: Brain, y_o: torch.Tensor, goal: dict[str, torch.Tensor],
                  weights: dict[str, float]) -> torch.Tensor:
    """(B, T, N) imagery, goal sensor vectors {P, Vd, Vv} -> (B, T) distance per step.

    Measured on the decoded sensors (Eq 2: x = sum_i y_i k_i), as the weighted sum over
    modalities of the mean squared difference per component: our TPMs are sharp, so distances
    between codes jump between ~0 and ~2 as soon as a sensor moves to the next node, which gives
    the search no slope; decoded distances are smooth and in the sensors' own scaled units.
    """
    d, s = 0.0, 0
    for k, n in zip(MODALITIES, brain.sizes, strict=True):
        w = weights.get(k, 0.0)
        if w:
            ref = brain.maps[k].ref.to(y_o)
            x = y_o[..., s:s + n] @ ref
            d = d + w * ((x - goal[k].to(y_o)) ** 2).mean(-1)
        s += n
    return d


def min_distance_loss(brain: Brain, goal: dict[str, torch.Tensor], weights: dict[str, float],
                      min_step: int, softmin: float = 0.0):
    """loss_fn for a backend's `is_grad` (`mtrnn.backends`): each imagery's distance at its own
    step of minimum distance (from `min_step` on), and the gradient that the IS descends: with
    `softmin` 0 that of d(t*), nonzero at t* only (the paper); otherwise that of the soft
    minimum L = sum_t w_t d(t), w = softmax(-d / softmin), dL/dd(t) = w_t (1 - (d(t) - L) /
    softmin)."""
    refs, s = [], 0
    for k, n in zip(MODALITIES, brain.sizes, strict=True):
        refs.append((k, s, n, brain.maps[k].ref))
        s += n

    def loss_fn(y_o: torch.Tensor):                      # (T, B, N)
        T, B, _ = y_o.shape
        dec = {k: y_o[..., a:a + n] @ ref.to(y_o) for k, a, n, ref in refs}
        d = sum(weights.get(k, 0.0) * ((dec[k] - goal[k].to(y_o)) ** 2).mean(-1)
                for k, *_ in refs)                       # (T, B)
        dd = d[min_step:]
        best, t_star = dd.min(0)
        if softmin > 0:
            p = torch.softmax(-dd / softmin, 0)                 # (T', B)
            soft = (p * dd).sum(0)
            dl = p * (1 - (dd - soft) / softmin)                # dL/dd(t)
        else:                                                   # d(t*) alone
            dl = torch.zeros_like(dd)
            dl[t_star, torch.arange(B, device=dd.device)] = 1.0
        grad = torch.zeros_like(y_o)
        for k, a, n, ref in refs:
            w = weights.get(k, 0.0)
            if w:
                ref = ref.to(y_o)
                diff = dec[k][min_step:] - goal[k].to(y_o)      # (T', B, dim)
                grad[min_step:, :, a:a + n] = ((2 * w / ref.shape[1]) * dl[..., None]
                                               * diff) @ ref.T
        return best, grad

    return loss_fn


def goal_of(obs, brain: Brain | None = None) -> dict[str, torch.Tensor]:
    """The goal sensor vectors of an observation (robots.env.Observation). With `brain`, as the
    robot perceives them: through its TPMs (decode(encode(x)), Eq 1-2), the same space its
    imagery lives in, so a soft TPM's reconstruction error does not count as distance."""
    x = {k: torch.as_tensor(np.asarray(getattr(obs, k)), dtype=torch.float64)
         for k in MODALITIES}
    if brain is None:
        return x
    code = brain.encode(x["P"][None].numpy(), x["Vd"][None].numpy(), x["Vv"][None].numpy())
    return {k: torch.as_tensor(v[0], dtype=torch.float64)
            for k, v in brain.decode(code).items()}


def random_starts(n: int, seed: int, n_is: int = 2) -> np.ndarray:
    """n IS activations drawn uniformly in (0.02, 0.98)^n_is (seeded)."""
    return np.random.default_rng(seed).uniform(0.02, 0.98, size=(n, n_is))


def grid_starts(n: int = 11) -> np.ndarray:
    """The IIS map's n x n starts: activations (i + 0.5) / n, IS unit 1 varying slowest."""
    a = (np.arange(n) + 0.5) / n
    A1, A2 = np.meshgrid(a, a, indexing="ij")
    return np.stack([A1.ravel(), A2.ravel()], 1)


def logit(a: np.ndarray) -> np.ndarray:
    a = np.clip(a, 1e-4, 1 - 1e-4)
    return np.log(a / (1 - a))


def search(brain: Brain, goal: dict[str, torch.Tensor], cfg: PlannerConfig,
           start_activations: np.ndarray | None = None, backend: str = "auto",
           device: str = "cpu") -> dict:
    """Search IS from many starts at once, the imagery's IS gradients by `backend` on `device`
    (`mtrnn.backends`). Returns per start: initial and final IS (potentials and activations),
    min distance, step of min distance, label; and the distinct plans."""
    problems = cfg.validate(max(brain.lengths.values()))
    if problems:
        raise ValueError("; ".join(problems))
    t0 = time.perf_counter()
    run = backends.get(backend, device)
    model = brain.model if torch.device(device).type == "cpu" else \
        copy.deepcopy(brain.model).to(device)
    dt = brain.dtype
    if start_activations is None:
        start_activations = random_starts(cfg.starts, cfg.seed, model.cfg.n_is)
    z = torch.nn.Parameter(torch.tensor(logit(start_activations), dtype=dt, device=device))
    B = z.shape[0]
    steps = cfg.steps or max(brain.lengths.values())
    mode = torch.ones(B, dtype=dt, device=device)
    x0 = brain.x0.to(device, dt).expand(B, -1)
    opt = Adam([z], lr=cfg.lr) if cfg.optim == "adam" else SGD([z], lr=cfg.lr)
    history = []
    for k in range(cfg.iterations):
        temp = cfg.softmin * max(0.0, 1 - k / (0.75 * cfg.iterations))
        loss_fn = min_distance_loss(brain, goal, cfg.weights, cfg.min_step, temp)
        best, grad, _ = run.is_grad(model, z.detach(), mode, x0, steps, loss_fn)
        z.grad = grad
        opt.step()
        history.append(best.cpu().numpy())
    z = z.detach().cpu()
    with torch.no_grad():
        img = brain.imagine(z, mode=1.0, steps=steps)
        d = goal_distance(brain, torch.as_tensor(img["y_o"], dtype=dt), goal,
                          cfg.weights)[:, cfg.min_step:]
        best, t_star = d.min(1)
    final = z.numpy()
    dist = best.cpu().numpy()
    if not np.isfinite(dist).all() or not np.isfinite(final).all():
        raise ValueError("the search gave non-finite distances or initial states (lower "
                         f"planner.lr, now {cfg.lr})")
    labels = [brain.classifier(P) for P in img["P"]]
    out = {
        "start_activation": np.asarray(start_activations).tolist(),
        "is": final.tolist(),
        "is_activation": (1 / (1 + np.exp(-final))).tolist(),
        "distance": dist.tolist(),
        "t_star": (t_star + cfg.min_step).cpu().numpy().tolist(),
        "labels": labels,
        "reached": (dist <= cfg.tolerance).tolist(),
        "history": np.asarray(history).tolist(),
        "wall_s": time.perf_counter() - t0,
    }
    out["plans"] = distinct_plans(out)
    return out


def distinct_plans(res: dict) -> list[dict]:
    """One plan per label among the starts that reached the goal: the closest start of each."""
    plans = {}
    for i, (lab, ok, d) in enumerate(zip(res["labels"], res["reached"], res["distance"],
                                         strict=True)):
        if not ok or lab == "X":
            continue
        if lab not in plans or d < plans[lab]["distance"]:
            plans[lab] = {"label": lab, "is": res["is"][i], "distance": d,
                          "t_star": res["t_star"][i], "start": i}
    for p in plans.values():
        p["starts"] = sum(1 for lab, ok in zip(res["labels"], res["reached"], strict=True)
                          if ok and lab == p["label"])
    return sorted(plans.values(), key=lambda p: p["distance"])
