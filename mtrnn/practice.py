"""Practice after imitation: the robot acts out what it learned only by watching, keeps the runs
that worked as sequences of its own, and trains on them (not in Arie et al. 2011).

Arie et al. (2011, Sec 3.2.2) end the imitation once the demonstrator's RL is learned; the
robot then acts it out. Here it goes on practising, in rounds:

1. it acts the action out in the simulator at `offsets` (placements of the block), `trials`
   times each, with the evaluation's sensor and actuator noise but noise seeds of its own
   (`seed`; the evaluation's are seed 0) and with the evaluation's acting rule;
2. each run whose outcome is the action (judged by the world's own check,
   `robots.outcome.judge`, as the evaluation's runs are) becomes one of its own (self-mode)
   sequences: its arm and neck readings without the sensor noise (as the teacher's recordings
   have them) and its retina; the newest `keep` per action and offset are kept;
3. training continues for `epochs` on the imitation's sequences plus the kept ones, the IS
   table frozen, so the map's rows stay where the imitation put them.

Success spreads round by round from the placements where the imitation already works to their
neighbours: a run that succeeded at one placement, taught back, makes the next one out work in
a later round. It is self-imitation learning (Oh, Guo, Singh & Lee 2018, "Self-imitation
learning", ICML; docs/references.md), with the imitation as the start. The default placements
lie halfway between the evaluation's (-2..+2 cm in 1 cm steps; `python -m mtrnn.workspace`:
-3..+3 cm in 0.5 cm steps), so no practised placement is one the evaluation scores. Measured:
docs/results.md, *Since 2026-12-18: practice after imitation*.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from mtrnn import execute as ex
from mtrnn.brain import Brain
from robots.demos import Demo
from robots.env import OFFSET_CM, placement_problems


@dataclass
class PracticeConfig:
    rounds: int = 0           # 0: no practice (the first training); experiment=imitate_rl: 4
    # placements (cm), halfway between the evaluation's
    offsets: list[float] = field(default_factory=lambda: [-2.75 + 0.5 * i for i in range(12)])
    trials: int = 2           # runs per placement and round
    keep: int = 2             # successful runs kept per action and placement: the newest
    epochs: int = 250         # training after each round
    seed: int = 1             # the runs' noise seeds (the evaluation's: 0)

    def validate(self, key: str = "practice") -> list[str]:
        p = []
        if not 0 <= self.rounds <= 100:
            p.append(f"{key}.rounds must be in 0..100, got {self.rounds}")
        for name in ("trials", "keep", "epochs"):
            if getattr(self, name) < 1:
                p.append(f"{key}.{name} must be >= 1, got {getattr(self, name)}")
        if self.seed < 1:
            p.append(f"{key}.seed must be >= 1 (seed 0 is the evaluation's noise), got "
                     f"{self.seed}")
        if not self.offsets:
            p.append(f"{key}.offsets is empty")
        return p + placement_problems(f"{key}.offsets", self.offsets, OFFSET_CM)


def practise_round(brain: Brain, actions: list[str], cfg: PracticeConfig, round_: int,
                   noise: float = ex.NOISE, feedback=ex.FEEDBACK, lead: float = ex.LEAD,
                   decode: str = ex.DECODE, workers: int | None = None) -> list[dict]:
    """One round's runs of each action at each placement: [{"action", "offset_cm", "trial",
    "label", "demo" (a self-mode `Demo` where the outcome is the action, else None)}], in
    the order action, placement, trial. The runs are shared out over `workers` forked
    processes as `mtrnn.execute.success_table`'s are."""
    jobs = [(a, off, k) for a in actions for off in cfg.offsets for k in range(cfg.trials)]
    intentions = {a: (brain.is_of(a), brain.lengths[a]) for a in actions}
    runs = ex.run_trials(brain, jobs, intentions, noise, cfg.seed + round_, tuple(feedback),
                         lead, workers, decode, record=True)
    out = []
    for (a, off, k), (label, run) in zip(jobs, runs, strict=True):
        demo = None
        if label == a:
            arrays = {"P": run.P_clean, "Vd": run.Vd_clean, "Vv": run.Vv, "block": run.block}
            demo = Demo(file=f"{a}_round{round_}_{off:+.2f}cm_{k}.npz", action=a, mode="self",
                        offset_cm=float(off), view_deg=0.0, outcome_ok=True,
                        arrays={n: v.astype(np.float32) for n, v in arrays.items()})
        out.append({"action": a, "offset_cm": float(off), "trial": k, "label": label,
                    "demo": demo})
    return out


def keep_newest(kept: list[Demo], new: list[Demo], keep: int) -> list[Demo]:
    """`kept` with `new` added, at most `keep` per (action, placement): the newest."""
    out = list(kept)
    for d in new:
        out.append(d)
        same = [x for x in out if (x.action, x.offset_cm) == (d.action, d.offset_cm)]
        for old in same[:-keep]:
            out.remove(old)
    return out


def practise(brain: Brain, actions: list[str], cfg: PracticeConfig, train, log=print,
             noise: float = ex.NOISE, feedback=ex.FEEDBACK, lead: float = ex.LEAD,
             decode: str = ex.DECODE) -> tuple[list[Demo], list[dict]]:
    """`cfg.rounds` rounds of practice of `actions` (see the module docstring); `train(kept)`
    continues the training with the kept runs added to the sequences it already has (the
    caller's: `apps.train`). Returns the kept runs and one report per round."""
    kept: list[Demo] = []
    report = []
    for r in range(cfg.rounds):
        t0 = time.perf_counter()
        runs = practise_round(brain, actions, cfg, r, noise, feedback, lead, decode)
        kept = keep_newest(kept, [x["demo"] for x in runs if x["demo"] is not None], cfg.keep)
        rep = {"round": r, "runs": {}, "succeeded": {}, "at_cm": {}, "kept": len(kept)}
        for a in actions:
            mine = [x for x in runs if x["action"] == a]
            ok = [x["offset_cm"] for x in mine if x["demo"] is not None]
            rep["runs"][a], rep["succeeded"][a] = len(mine), len(ok)
            rep["at_cm"][a] = sorted(set(ok))
        log(f"practice round {r + 1}/{cfg.rounds}: " + ", ".join(
            f"{a} {rep['succeeded'][a]}/{rep['runs'][a]} (at {_cm(rep['at_cm'][a])})"
            for a in actions) + f"; training on {len(kept)} kept runs")
        if kept:
            train(kept)
        rep["wall_s"] = time.perf_counter() - t0
        report.append(rep)
    return kept, report


def _cm(offsets: list[float]) -> str:
    return " ".join(f"{o:+g}" for o in offsets) + " cm" if offsets else "none"
