"""Corrective training on the robot's own readings: after the first training the robot acts out
each taught self-mode sequence, and what its sensors read while it acted becomes the training
input, the teacher's codes staying the targets (not in Arie et al. 2011).

The training feeds the network the teacher's readings (70 % of its input, `loop.open_ratio`).
Acting, it reads what its own movements make: a carry a little shorter, the neck a little
behind, the block a little elsewhere on the retina. Those readings the teaching never showed,
and the network's answer to them can pull the course toward another action's (a held block
carried back toward L's side: docs/results.md). Here, in `rounds`:

1. the robot acts out each taught self-mode sequence's action at that sequence's placement,
   `trials` times, with the evaluation's acting rule and sensor and actuator noise, but noise
   seeds of its own (`seed`; the evaluation's are seed 0), for as many steps as the sequence;
2. each run's readings, with the sensor noise the network acted on, are encoded by the TPMs
   (Eq 1) into one input variant of that sequence, whatever the run's outcome; the
   demonstrator's sequences keep their own input. `clean` more variants keep the teacher's
   input (or `loop.input_noise`'s noisy variants), so the epochs cycle through both;
3. training continues for `epochs` at the optimizer's continuation rate (`optim.continue_lr`),
   the targets the teacher's codes: from where the robot really is at step t, the taught course
   goes on like this.

It is dataset aggregation (DAgger; Ross, Gordon & Bagnell 2011, "A reduction of imitation
learning and structured prediction to no-regret online learning", AISTATS) with the recorded
teacher as the expert, time-aligned as in "data as demonstrator" (Venkatraman, Hebert & Bagnell
2015, "Improving multi-step prediction of learned time series models", AAAI): the input
states are the learner's own, the targets the teacher's at the same step. Measured:
docs/results.md, *Corrective training on the robot's own readings*.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import torch

from mtrnn import execute as ex
from mtrnn.brain import Brain
from mtrnn.data import Batch, encode
from robots.demos import Demo


@dataclass
class CorrectiveConfig:
    rounds: int = 0     # 0: none; the imitation never runs it (conf/experiment/imitate_rl.yaml)
    trials: int = 4     # runs per taught self-mode sequence and round
    clean: int = 4      # variants of the teacher's own input beside the runs'
    epochs: int = 250   # training after each round
    seed: int = 7       # the runs' noise seeds (the evaluation's: 0; the practice's: 1..)

    def validate(self, key: str = "corrective") -> list[str]:
        p = []
        if not 0 <= self.rounds <= 100:
            p.append(f"{key}.rounds must be in 0..100, got {self.rounds}")
        if self.epochs < 1:
            p.append(f"{key}.epochs must be >= 1, got {self.epochs}")
        # each variant is a copy of the batch's codes (~6 MB for the shipped set)
        if not 1 <= self.trials <= 64:
            p.append(f"{key}.trials must be in 1..64, got {self.trials}")
        if not 0 <= self.clean <= 64:
            p.append(f"{key}.clean must be in 0..64, got {self.clean}")
        if self.seed < 1:
            p.append(f"{key}.seed must be >= 1 (seed 0 is the evaluation's noise), got "
                     f"{self.seed}")
        return p


def act_taught(brain: Brain, demos: list[Demo], cfg: CorrectiveConfig, round_: int,
               noise: float = ex.NOISE, feedback=ex.FEEDBACK, lead: float = ex.LEAD,
               decode: str = ex.DECODE, workers: int | None = None) -> list[dict]:
    """Each self-mode sequence of `demos` acted out `cfg.trials` times from its action's IS at
    its placement: [{"row" (its index in `demos`), "trial", "label" (the outcome), "run" (the
    `mtrnn.execute.Execution`, as long as the longest taught sequence of the action)}], in the
    order row, trial. The runs are shared out over `workers` forked processes as
    `mtrnn.execute.success_table`'s are."""
    rows = [i for i, d in enumerate(demos) if d.mode == "self"]
    steps = {}
    for i in rows:
        a = demos[i].action
        steps[a] = max(steps.get(a, 0), demos[i].steps)
    intentions = {a: (brain.is_of(a), n) for a, n in steps.items()}
    order = [(i, k) for i in rows for k in range(cfg.trials)]
    jobs = [(demos[i].action, demos[i].offset_cm, k) for i, k in order]
    runs = ex.run_trials(brain, jobs, intentions, noise, cfg.seed + round_, tuple(feedback),
                         lead, workers, decode, record=True)
    return [{"row": i, "trial": k, "label": label, "run": run}
            for (i, k), (label, run) in zip(order, runs, strict=True)]


def corrective_batch(batch: Batch, demos: list[Demo], brain: Brain, runs: list[dict],
                     trials: int, clean: int) -> Batch:
    """`batch` whose input cycles through `trials` variants made of `runs` (`act_taught`: each
    self-mode row's k-th run's noisy readings, encoded by the TPMs) and `clean` variants of its
    own input (the teacher's codes, or `batch.inputs`' variants in turn); the demonstrator's
    rows keep their own input in every variant, and the targets stay `batch.q`."""
    if [d.file for d in demos] != batch.names:
        raise ValueError("corrective_batch: the demos are not the batch's, in its order")
    own = batch.q[None] if batch.inputs is None else batch.inputs
    K = trials + clean
    inputs = torch.stack([own[k % len(own)] for k in range(K)]).clone()
    for r in runs:
        i, k, run = r["row"], r["trial"], r["run"]
        n = demos[i].steps
        inputs[k, i, :n] = encode(brain.maps, run.P[:n], run.Vd[:n], run.Vv[:n]).to(inputs.dtype)
    return replace(batch, inputs=inputs)


def tally(demos: list[Demo], runs: list[dict]) -> dict[str, list[int]]:
    """{action: [runs whose outcome was the action, runs]} over a round's runs."""
    out: dict[str, list[int]] = {}
    for r in runs:
        a = demos[r["row"]].action
        n = out.setdefault(a, [0, 0])
        n[0] += r["label"] == a
        n[1] += 1
    return out


__all__ = ["CorrectiveConfig", "act_taught", "corrective_batch", "tally"]
