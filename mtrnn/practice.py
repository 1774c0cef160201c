"""Practice after imitation: the robot acts out what it learned only by watching, keeps the runs
that worked as sequences of its own, and trains on them (not in Arie et al. 2011).

Arie et al. (2011, Sec 3.2.2) end the imitation once the demonstrator's RL is learned; the robot
then acts it out. Here it goes on practising, in rounds:

1. it acts the action out in the simulator at `offsets` (placements of the block), `trials` times
   each, with the evaluation's sensor and actuator noise but noise seeds of its own (`seed`; the
   evaluation's are seed 0) and with the evaluation's acting rule;
2. each run whose outcome is the action (judged by the world's own check, `robots.outcome.judge`,
   as the evaluation's runs are) becomes one of its own (self-mode) sequences: its arm and neck
   readings without the sensor noise (as the teacher's recordings have them) and its retina; the
   newest `keep` per action and offset are kept;
3. where no run of the action has been kept yet, the kept runs from placements at most
   `transfer_cm` away are replayed there as arm courses, and a replay whose outcome is the
   action is kept as a run of that placement (`transfer`);
4. training continues for `epochs` on the imitation's sequences plus the kept ones, the IS table
   frozen, so the map's rows stay where the imitation put them;
5. the IS map is measured; a round that leaves more than `max_x` of it distorted is trained
   again from before it with half the epochs, and half again down to `min_epochs` (the same
   runs, taught more gently, move the map less); where even that leaves it over, the round is
   undone and the next starts from before it with runs of its own (the map is the network's
   repertoire: practising one action must not cost the others).

Success spreads round by round from the placements where the imitation already works to their
neighbours: a run that succeeded at one placement, taught back, makes the next one out work in a
later round; the replays carry it on where the network's own runs stall. It is self-imitation
learning (Oh, Guo, Singh & Lee 2018, "Self-imitation learning", ICML; docs/references.md), with
the imitation as the start. The default placements lie halfway between the evaluation's (-2..+2
cm in 1 cm steps; `python -m mtrnn.workspace`: -3..+3 cm in 0.5 cm steps), so no practised
placement is one the evaluation scores. Measured: docs/results.md, *Since 2026-12-18: practice
after imitation* and *Replays and a map guard in the practice*.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from mtrnn import execute as ex
from mtrnn.brain import Brain
from mtrnn.threads import torch_threads
from robots.demos import Demo
from robots.env import OFFSET_CM, placement_problems
from robots.outcome import Outcome, clearance, clears, peak_step


@dataclass
class PracticeConfig:
    rounds: int = 0           # 0: no practice (the first training); experiment=imitate_rl: 4
    # placements (cm), halfway between the evaluation's
    offsets: list[float] = field(default_factory=lambda: [-2.75 + 0.5 * i for i in range(12)])
    trials: int = 2           # runs per placement and round
    keep: int = 2             # successful runs kept per action and placement: the newest
    epochs: int = 250         # training after each round
    seed: int = 1             # the runs' noise seeds (the evaluation's: 0)
    # a round whose training leaves more than this share of the IS map distorted (X) is
    # undone (the next starts from before it); None: no such check
    max_x: float | None = 0.05
    # where no run has succeeded yet: replay the kept runs from placements this near (cm) as
    # arm courses there (`transfer`); 0: no replays
    transfer_cm: float = 0.5
    # a round over max_x is trained again from before it with half the epochs, and half again,
    # down to this many, before it is undone; >= epochs: undone at once
    min_epochs: int = 60
    # a success is kept only with this margin (cm) over the world's check of each half
    # (`clear`); 0: every success (measured at 0.3: docs/results.md, *A margin on the kept
    # runs*)
    margin_cm: float = 0.0
    # False: a kept run is taught only from the step its first primitive peaked on
    # (`robots.outcome.peak_step`: R's block farthest right, U's highest), as its first half
    # is one the teaching already has, done less well (measured over seeds 0-7, not yet the
    # default: docs/results.md, *Kept runs taught from R's end*); True: the whole run
    whole_runs: bool = True

    def validate(self, key: str = "practice") -> list[str]:
        p = []
        if not 0 <= self.rounds <= 100:
            p.append(f"{key}.rounds must be in 0..100, got {self.rounds}")
        for name in ("trials", "keep", "epochs", "min_epochs"):
            if getattr(self, name) < 1:
                p.append(f"{key}.{name} must be >= 1, got {getattr(self, name)}")
        if self.seed < 1:
            p.append(f"{key}.seed must be >= 1 (seed 0 is the evaluation's noise), got "
                     f"{self.seed}")
        if self.max_x is not None and not 0 <= self.max_x <= 1:
            p.append(f"{key}.max_x must be in [0, 1] or null, got {self.max_x}")
        if not 0 <= self.margin_cm <= 5:
            p.append(f"{key}.margin_cm must be in 0..5, got {self.margin_cm}")
        if not 0 <= self.transfer_cm <= 6:
            p.append(f"{key}.transfer_cm must be in 0..6, got {self.transfer_cm}")
        if not self.offsets:
            p.append(f"{key}.offsets is empty")
        return p + placement_problems(f"{key}.offsets", self.offsets, OFFSET_CM)


def practise_round(brain: Brain, actions: list[str], cfg: PracticeConfig, round_: int,
                   noise: float = ex.NOISE, feedback=ex.FEEDBACK, lead: float = ex.LEAD,
                   decode: str = ex.DECODE, workers: int | None = None) -> list[dict]:
    """One round's runs of each action at each placement: [{"action", "offset_cm", "trial",
    "label", "clearance_cm" (`robots.outcome.clearance`), "demo" (a self-mode `Demo` where
    the outcome is the action, else None)}], in the order action, placement, trial. The runs
    are shared out over `workers` forked processes as `mtrnn.execute.success_table`'s are."""
    jobs = [(a, off, k) for a in actions for off in cfg.offsets for k in range(cfg.trials)]
    intentions = {a: (brain.is_of(a), brain.lengths[a]) for a in actions}
    runs = ex.run_trials(brain, jobs, intentions, noise, cfg.seed + round_, tuple(feedback),
                         lead, workers, decode, record=True)
    out = []
    for (a, off, k), (label, run) in zip(jobs, runs, strict=True):
        demo = None
        if label == a and clear(run.outcome, cfg.margin_cm):
            demo = _own(run, f"{a}_round{round_}_{off:+.2f}cm_{k}.npz", a, off, cfg.whole_runs)
        out.append({"action": a, "offset_cm": float(off), "trial": k, "label": label,
                    "clearance_cm": 100 * clearance(run.outcome), "demo": demo})
    return out


def clear(outcome: Outcome, margin_cm: float) -> bool:
    """Whether a successful run passed the world's check by `margin_cm` on each half
    (`robots.outcome.clears`). With a margin a run that only just succeeded is not taught
    back: taught, its course becomes the network's and the next round's runs succeed by less
    again, which on one seed ratchets R's carry down to the check's 1.5 cm (docs/results.md,
    *A margin on the kept runs*)."""
    return clears(outcome, margin_cm / 100)


def _own(run: ex.Execution, file: str, action: str, offset_cm: float, whole: bool) -> Demo:
    """A run as one of the robot's own self-mode sequences: its readings without the sensor
    noise, as the teacher's recordings have them, taught from its first primitive's peak on
    unless `whole`."""
    arrays = {"P": run.P_clean, "Vd": run.Vd_clean, "Vv": run.Vv, "block": run.block}
    return Demo(file=file, action=action, mode="self", offset_cm=float(offset_cm), view_deg=0.0,
                outcome_ok=True, arrays={n: v.astype(np.float32) for n, v in arrays.items()},
                loss_from=1 if whole else peak_step(run.block, action[0]))


def transfer(kept: list[Demo], actions: list[str], cfg: PracticeConfig, round_: int,
             noise: float = ex.NOISE, lead: float = ex.LEAD,
             workers: int | None = None) -> list[dict]:
    """At each placement where no run of an action has been kept yet, replay up to
    `cfg.trials` kept runs of it from placements at most `cfg.transfer_cm` away (the nearest,
    then the newest first) as arm courses (`mtrnn.execute.follow`: the network is not asked),
    with the block there: a course that worked 0.5 cm away often works here too (measured:
    docs/results.md), and once taught back the network's own runs here can succeed in a later
    round, so success spreads past where the network's runs alone stall. [{"action",
    "offset_cm", "from_cm", "label", "clearance_cm", "demo" (a `Demo` at this placement
    where the outcome is the action, else None)}]. The noise seeds are the round's, after its
    own runs'."""
    jobs = []
    for a in actions:
        mine = [d for d in kept if d.action == a]
        reached = {d.offset_cm for d in mine}
        for off in cfg.offsets:
            if off in reached:
                continue
            near = [d for d in reversed(mine) if abs(d.offset_cm - off) <= cfg.transfer_cm + 1e-9]
            near.sort(key=lambda d: abs(d.offset_cm - off))   # stable: the newest first
            jobs += [(a, float(off), cfg.trials + k, d) for k, d in enumerate(near[:cfg.trials])]
    runs = ex.follow_trials([(d.P, off, k) for _, off, k, d in jobs], noise,
                            cfg.seed + round_, lead, workers)
    out = []
    for (a, off, k, src), run in zip(jobs, runs, strict=True):
        ok = run.outcome.label == a and clear(run.outcome, cfg.margin_cm)
        out.append({"action": a, "offset_cm": off, "from_cm": src.offset_cm,
                    "label": run.outcome.label, "clearance_cm": 100 * clearance(run.outcome),
                    "demo": _own(run, f"{a}_round{round_}_{off:+.2f}cm_from{src.offset_cm:+.2f}"
                                      f"cm_{k}.npz", a, off, cfg.whole_runs) if ok else None})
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
             decode: str = ex.DECODE, map_n: int = 21) -> tuple[list[Demo], list[dict]]:
    """`cfg.rounds` rounds of practice of `actions` (see the module docstring); `train(kept,
    epochs)` continues the training for `epochs` with the kept runs added to the sequences it
    already has (the caller's: `apps.train`). After each round's training the share of the
    `map_n` x `map_n` IS map left distorted is measured (`is_map_x`); where a round takes it
    over `cfg.max_x` (or, already over before the practice, higher still), it is trained again
    from before it with half the epochs, down to `cfg.min_epochs` (the report's `epochs`: the
    last tried), and where still over it is undone: the next one starts from the parameters
    and kept runs as they were before it. Returns the kept runs and one report per round."""
    from mtrnn.ismap import is_map

    def share_x() -> float:
        with torch_threads(1):       # as the evaluation's map (apps.train.evaluate)
            return is_map(brain, map_n)["share"]["X"]

    bound = None if cfg.max_x is None else max(cfg.max_x, share_x())
    kept: list[Demo] = []
    clear_of: dict[str, float] = {}        # each kept run's clearance (cm), by file
    report = []
    for r in range(cfg.rounds):
        t0 = time.perf_counter()
        runs = practise_round(brain, actions, cfg, r, noise, feedback, lead, decode)
        before = (kept, {k: v.clone() for k, v in brain.model.state_dict().items()})
        kept = keep_newest(kept, [x["demo"] for x in runs if x["demo"] is not None], cfg.keep)
        replays = transfer(kept, actions, cfg, r, noise, lead) if cfg.transfer_cm > 0 else []
        clear_of.update({x["demo"].file: x["clearance_cm"] for x in runs + replays
                         if x["demo"] is not None})
        kept = keep_newest(kept, [x["demo"] for x in replays if x["demo"] is not None],
                           cfg.keep)
        rep = {"round": r, "runs": {}, "succeeded": {}, "at_cm": {}, "replays": {},
               "replays_succeeded": {}, "replayed_at_cm": {}, "kept": len(kept)}
        for a in actions:
            rep["runs"][a], rep["succeeded"][a], rep["at_cm"][a] = _tally(runs, a)
            rep["replays"][a], rep["replays_succeeded"][a], rep["replayed_at_cm"][a] = \
                _tally(replays, a)
        log(f"practice round {r + 1}/{cfg.rounds}: " + ", ".join(
            f"{a} {rep['succeeded'][a]}/{rep['runs'][a]} (at {_cm(rep['at_cm'][a])})"
            + (f", replayed {rep['replays_succeeded'][a]}/{rep['replays'][a]} (at "
               f"{_cm(rep['replayed_at_cm'][a])})" if replays else "")
            for a in actions) + f"; training on {len(kept)} kept runs")
        epochs = cfg.epochs
        if kept:
            train(kept, epochs)
        rep["is_map_x"] = share_x()
        while bound is not None and kept and rep["is_map_x"] > bound \
                and epochs // 2 >= cfg.min_epochs:
            # gentler: the same runs taught with fewer epochs move the map less
            epochs //= 2
            log(f"practice round {r + 1}: {100 * rep['is_map_x']:.1f} % of the IS map "
                f"distorted, over {100 * bound:g} % (practice.max_x); trained again from "
                f"before it with {epochs} epochs")
            brain.model.load_state_dict(before[1])
            train(kept, epochs)
            rep["is_map_x"] = share_x()
        rep["epochs"] = epochs if kept else 0
        rep["undone"] = bound is not None and rep["is_map_x"] > bound
        rep["wall_s"] = time.perf_counter() - t0
        report.append(rep)
        if rep["undone"]:
            kept = before[0]
            brain.model.load_state_dict(before[1])
            rep["kept"] = len(kept)
            log(f"practice round {r + 1} undone: {100 * rep['is_map_x']:.1f} % of the IS map "
                f"distorted, over {100 * bound:g} % (practice.max_x); the next round starts "
                f"from before it")
        # the kept runs' median clearance over the world's check: where it falls round by
        # round, the practice teaches runs that succeed by less and less (seed 7's R carry)
        rep["kept_clearance_cm"] = {
            a: float(np.median([clear_of[d.file] for d in kept if d.action == a]))
            for a in actions if any(d.action == a for d in kept)}
    return kept, report


def _tally(runs: list[dict], action: str) -> tuple[int, int, list[float]]:
    """Of `action`'s runs: how many, how many succeeded, and where (cm)."""
    mine = [x for x in runs if x["action"] == action]
    ok = [x["offset_cm"] for x in mine if x["demo"] is not None]
    return len(mine), len(ok), sorted(set(ok))


def _cm(offsets: list[float]) -> str:
    return " ".join(f"{o:+g}" for o in offsets) + " cm" if offsets else "none"
