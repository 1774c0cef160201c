"""The partner-aware HOAP-3, one joint task at the bench: the robot watches the demonstrator in
MuJoCo, its MTRNN's intention evidence (`mtrnn.evidence`) feeds the selector's fields
(conf/dnf/selector.yaml), the fields decide, and the MTRNN enacts the winning intention with the
sensory-guided execution (`mtrnn.execute.Actor`), until its condition of satisfaction.

Each control step (10 Hz) while the partner acts: the world steps (the demonstrator's script),
the robot perceives (retina, neck, its own arms), the evidence scores every learned intention,
and its posterior enters ASL (and, summed over the intentions sharing one, AOL_first), its
novelty flag NOVEL; the fields take `substeps` Euler steps. AEL's winner, held for `hold_steps`,
is a decision: an intention to enact, or a warning (the robot says the partner's action goes
against the shared goal; a partner who heeds it stops, setting the block down). Then it is the
robot's turn: for `complete`, the demonstrator hands over with the block left where it is
(`Hoap3Env.hand_over`) and the robot joins its intention at the step where the first primitive
ends in its own imagery (the partner did that part); for `imitate` and `take_turns` the block is
set up again, as for a new trial, and the robot enacts the whole intention. Its behaviour ends by
its condition of satisfaction, computed online from the perceived outcome (the block's course so
far, by the world's outcome check, and the arms back home), or fails when none came by its
taught length plus `margin_steps`. The CoS is remembered (DONE, DONE_act), so nothing done is
done again.

`run` returns the timeline (every decision, warning, error, the novelty, the hand-over, the
enacted intention and its IS, the outcome and its CoS, the evidence over time) and the history
(fields, retina frames), of which every figure is a function.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np
import torch

from dnf.architecture import Architecture
from dnf.config import ArchitectureConfig
from joint.scenario import merged
from mtrnn.brain import Brain
from mtrnn.evidence import EvidenceConfig, IntentionEvidence, primitive_posterior
from mtrnn.execute import (
    DECODE,
    FEEDBACK,
    LEAD,
    Actor,
    decode_problems,
    feedback_problems,
    target,
)
from mtrnn.threads import torch_threads
from robots.demonstrator import Demonstrator
from robots.env import EnvConfig, Hoap3Env
from robots.goal import reached
from robots.outcome import judge, tilt_deg
from selector.intentions import Intention, goals, intentions
from selector.perception import hand_at_side
from selector.task import TaskConfig

TIP_DEG = 45.0
UNLEARNED_HINT = ("the partner's action is not one the robot has learned; to learn RL from the "
                  "demonstrator: python train.py experiment=imitate_rl")


@dataclass
class LoopConfig:
    substeps: int = 8            # field Euler steps per control step (dt = 12.5 ms of fields)
    hold_steps: int = 2          # control steps a winner must hold to be a decision
    wait_steps: int = 30         # on its turn the robot waits this long for a decision
    margin_steps: int = 30       # an enacted intention fails without CoS after length + this
    cos_steps: int = 3           # the outcome and the arms at home must hold this long
    home_still: float = 0.03     # arms at home: RMS distance from home (scaled joint units)
    warn_steps: int = 10         # control steps the warning takes to say
    prefer: float = 0.05         # a weak preference for the earlier learned (breaks ties)
    on: float = 1.5              # amplitude of an on/off input (task, goal, turn, CoS, novelty)
    gain: float = 1.2            # the evidence's posterior times this into ASL and AOL_first
    side: float = 0.3            # share of the partner's hand at the block's side that is seen
                                 # as "at the side" (selector.perception)
    evidence: EvidenceConfig = field(default_factory=EvidenceConfig)
    feedback: list[float] = field(default_factory=lambda: list(FEEDBACK))
    lead: float = LEAD
    decode: str = DECODE
    noise: float = 0.0           # sensor and actuator noise (seeded), as mtrnn.execute's trials
    seed: int = 0

    def validate(self, where: str = "loop") -> list[str]:
        p = []
        for k, lo, hi in (("substeps", 1, 20), ("hold_steps", 1, 50), ("wait_steps", 1, 500),
                          ("margin_steps", 0, 500), ("cos_steps", 1, 50),
                          ("warn_steps", 1, 100)):
            if not lo <= getattr(self, k) <= hi:
                p.append(f"{where}.{k} must be in {lo}..{hi}, got {getattr(self, k)}")
        if not 0 < self.home_still < 0.5:
            p.append(f"{where}.home_still must be in (0, 0.5), got {self.home_still}")
        for k, lo, hi in (("prefer", 0, 1), ("on", 0.5, 5), ("gain", 0.5, 5), ("side", 0.05, 1),
                          ("lead", 0, 2)):
            if not lo <= getattr(self, k) <= hi:
                p.append(f"{where}.{k} must be in [{lo}, {hi}], got {getattr(self, k)}")
        p += decode_problems(f"{where}.decode", self.decode)
        p += feedback_problems(f"{where}.feedback", self.feedback)
        if not 0 <= self.noise <= 0.5:
            p.append(f"{where}.noise must be in [0, 0.5], got {self.noise}")
        if self.seed < 0:
            p.append(f"{where}.seed must be >= 0, got {self.seed}")
        return p + self.evidence.validate(f"{where}.evidence")


def knocked_out(cfg: ArchitectureConfig, fields: list[str]) -> ArchitectureConfig:
    """The architecture with every coupling from or to `fields` cut (a lesion)."""
    if not fields:
        return cfg
    keep = [c for c in cfg.connections
            if c.source.split(".")[0] not in fields and c.target.split(".")[0] not in fields]
    return ArchitectureConfig(name=f"{cfg.name}-{'-'.join(fields)}", dt=cfg.dt,
                              fields=cfg.fields, connections=keep)


class Bench:
    """One task's run (see the module docstring); `run()` returns (timeline, history)."""

    def __init__(self, task: TaskConfig, brain: Brain, arch_cfg: ArchitectureConfig,
                 cfg: LoopConfig | None = None):
        self.task, self.brain, self.cfg = task, brain, cfg or LoopConfig()
        self.intentions: list[Intention] = intentions(brain)
        self.by_name = {i.name: i for i in self.intentions}
        self.goal_cfgs = goals()
        self.arch = Architecture(knocked_out(arch_cfg, task.knockout), seed=self.cfg.seed)
        self.env = Hoap3Env(EnvConfig(obs_noise=self.cfg.noise, act_noise=self.cfg.noise,
                                      seed=self.cfg.seed))
        self.demo = Demonstrator(self.env)
        self.evidence = IntentionEvidence(brain, self.cfg.evidence)
        self.t = 0                            # control steps since the start
        self.candidate: tuple[str | None, int] = (None, 0)
        self.decision: str | None = None
        self.tl = {"task": task.name, "kind": task.task, "goal": task.goal or None,
                   "learned": list(brain.actions), "decisions": [], "warnings": [],
                   "errors": [], "novel": [], "turns": [], "evidence": [], "notes": []}
        self.qpos_hist: list[np.ndarray] = []
        self.classes_hist: list[np.ndarray] = []
        self.phase = "partner"
        self.warned_at: int | None = None
        self.fields_hist: list[torch.Tensor] = []

    # -- the fields ---------------------------------------------------------------------------
    def base_inputs(self) -> dict[str, tuple[str, float]]:
        on = self.cfg.on
        w = {f"task.{self.task.task}": (f"TASK.{self.task.task}", on)}
        if self.task.goal:
            w["goal"] = (f"GOAL.{self.task.goal}", on)
        n = len(self.intentions)
        for k, i in enumerate(self.intentions):
            w[f"prefer.{i.name}"] = (f"TURNS.{i.name}", self.cfg.prefer * (n - k) / n)
        return w

    def step_fields(self, want: dict, obs) -> None:
        if self.warned_at is not None and self.t >= self.warned_at + self.cfg.warn_steps:
            # said: the warning's CoS; the error it answered is handled
            want = {**want, "said.warn": ("AEL.warn", -self.cfg.on),
                    "said.error": ("EML", -self.cfg.on)}
        self.arch.apply_inputs(want)
        for _ in range(self.cfg.substeps):
            self.arch.step()
        self.fields_hist.append(self.arch.u.clone())
        self.qpos_hist.append(self.env.data.qpos.copy())
        self.classes_hist.append(obs.classes.copy())
        self._watch()
        self.t += 1

    def _watch(self) -> None:
        a, tl, t = self.arch, self.tl, self.t
        w = a.winner("AEL")
        cand, since = self.candidate
        if w != cand:
            self.candidate = (w, t)
        elif w is not None and w != self.decision and t - since + 1 >= self.cfg.hold_steps:
            self.decision = w
            tl["decisions"].append({"t": t, "s": round(t / self.env.cfg.control_hz, 2),
                                    "action": w, "phase": self.phase})
        elif w is None and cand is None and t - since + 1 >= self.cfg.hold_steps:
            self.decision = None
        for g in a.active("EML"):
            if not tl["errors"] or tl["errors"][-1]["goal"] != g or \
                    tl["errors"][-1]["t_last"] < t - 1:
                tl["errors"].append({"t": t, "goal": g, "t_last": t})
            else:
                tl["errors"][-1]["t_last"] = t
        if a.active("NOVEL") and not tl["novel"]:
            tl["novel"].append({"t": t, "what": UNLEARNED_HINT})

    # -- the partner's turn -------------------------------------------------------------------
    def watch(self, k: int, pc, base: dict) -> dict:
        env, demo, ev = self.env, self.demo, self.evidence
        obs = env.reset(offset_cm=pc.offset_cm, view_deg=pc.view_deg, mode="other",
                        seed=self.cfg.seed * 1000 + k)
        ev.reset()
        demo.begin(pc.does)
        turn = {"round": k, "partner": pc.does, "view_deg": pc.view_deg,
                "offset_cm": pc.offset_cm, "t_start": self.t, "blocks": [obs.block]}
        second = False            # the demonstrator has moved on to its second primitive
        self.warned_at = None
        seen: dict = {}           # what the robot perceives of the partner (field inputs)
        while True:
            hidden = bool(pc.occlude) and pc.occlude[0] <= self.t - turn["t_start"] < \
                pc.occlude[1]
            env.occlude(hidden)
            nxt = demo.step()
            if nxt is None:
                break
            obs = nxt
            turn["blocks"].append(obs.block)
            second |= demo.label in "KL" and not demo.stopped
            if not demo.stopped:        # the partner acts: the evidence speaks
                # hidden: the retina does not see them, and the neck (which tracks the block)
                # holds still, so neither Vv nor Vd says anything about the partner
                r = ev.observe(obs.P, obs.Vd, obs.Vv, ("Vd", "Vv") if hidden else ())
                if r is not None:
                    self.tl["evidence"].append({"t": self.t, "round": k,
                                                "posterior": r.posterior.round(4).tolist(),
                                                "nll": r.nll.round(3).tolist(),
                                                "switch_gain": round(r.switch_gain, 3),
                                                "hidden": hidden})
                    seen = self.evidence_inputs(r)
                at_side = not hidden and hand_at_side(obs.classes, obs.own) >= self.cfg.side
                seen["side"] = ("AOL_side.side", self.cfg.on if at_side else 0.0)
            else:                       # the partner gave its action up: so does ASL
                seen = {k_: v for k_, v in seen.items() if not k_.startswith("asl.")}
                seen["side"] = ("AOL_side.side", 0.0)
            want = base | seen
            self.step_fields(want, obs)
            if self.decision == "warn" and self.warned_at is None:
                self.warned_at = self.t
                self.tl["warnings"].append({"t": self.t, "s": round(self.t / 10, 2),
                                            "round": k, "partner_primitive": demo.label,
                                            "heeded": pc.heeds_warning})
                if pc.heeds_warning:
                    demo.stop()
        env.occlude(False)
        turn["t_end"] = self.t
        turn["partner_first_done"] = second or len(pc.does) == 1
        turn["recognised"] = ev.history().label if ev.t else None
        turn["stopped"] = demo.stopped
        turn["seen"] = seen
        return turn

    def evidence_inputs(self, r) -> dict:
        g, on = self.cfg.gain, self.cfg.on
        names = [i.name for i in self.intentions]
        w = {f"asl.{a}": (f"ASL.{a}", g * float(p)) for a, p in zip(names, r.posterior,
                                                                     strict=True)}
        for prim, p in primitive_posterior(r.posterior, names, 0).items():
            w[f"aol.{prim}"] = (f"AOL_first.{prim}", g * float(p))
        if r.novel:
            w["novel"] = ("NOVEL.novel", on)
        return w

    # -- the robot's turn ---------------------------------------------------------------------
    def act(self, turn: dict, base: dict, done_acts: set, done_goals: set) -> None:
        env, cfg, task = self.env, self.cfg, self.task
        if task.task == "complete":
            obs = env.hand_over()
        else:                                   # a new trial: the block set up again
            obs = env.reset(offset_cm=turn["offset_cm"], mode="self",
                            seed=self.cfg.seed * 1000 + 500 + turn["round"])
            turn["blocks"] = [obs.block]
        turn["t_hand_over"] = self.t
        # what was seen of the partner stays the input (the evidence's last posterior)
        base = {**base, **turn.pop("seen"), "turn": ("TURN.robot", cfg.on)}
        base.pop("side", None)
        chosen, waited = None, 0
        while chosen is None and waited < cfg.wait_steps:
            if self.decision in self.by_name:
                chosen = self.decision
                break
            self.step_fields(base, obs)
            obs = env.step()
            turn["blocks"].append(obs.block)
            waited += 1
        turn["enacted"] = chosen
        if chosen is None:
            turn["outcome"] = judge(np.asarray(turn["blocks"])).label
            self.tl["notes"].append(f"round {turn['round']}: no intention enacted"
                                    + (f" ({UNLEARNED_HINT})" if self.tl["novel"] else ""))
            return
        it = self.by_name[chosen]
        start = it.midpoint if task.task == "complete" and turn["partner_first_done"] else 0
        turn["intention"] = {"name": chosen, "is": it.is_value.tolist(), "from_step": start,
                             "t_start": self.t}
        with torch_threads(1):
            actor = Actor(self.brain, it.is_value, obs, tuple(cfg.feedback), cfg.decode, start)
            home = self.brain.classifier.home
            held, cos_t = 0, None
            for _ in range(it.steps - start + cfg.margin_steps):
                p_hat = actor.predict(obs)
                obs = env.step_scaled(target(p_hat, obs.P, cfg.lead))
                turn["blocks"].append(obs.block)
                blocks = np.asarray(turn["blocks"])
                out = judge(blocks)
                ok = reached(self.goal_cfgs[task.goal], out, blocks) if task.task == \
                    "complete" else out.label == chosen
                at_home = np.sqrt(np.mean((obs.P - home) ** 2)) < cfg.home_still
                held = held + 1 if ok and at_home else 0
                self.step_fields(base | self._done_inputs(done_acts, done_goals), obs)
                if held >= cfg.cos_steps:
                    cos_t = self.t
                    break
        turn["outcome"] = judge(np.asarray(turn["blocks"])).label
        turn["cos"] = {"t": cos_t, "reached": cos_t is not None,
                       "what": (f"goal {task.goal}" if task.task == "complete"
                                else f"outcome {chosen}") + " and the arms at home"}
        if cos_t is not None:
            done_acts.add(chosen)
            done_goals.update(it.goals)

    def _done_inputs(self, done_acts: set, done_goals: set) -> dict:
        on = self.cfg.on
        w = {f"done.{a}": (f"DONE_act.{a}", on) for a in done_acts}
        w.update({f"doneg.{g}": (f"DONE.{g}", on) for g in done_goals})
        return w

    # -- the task -----------------------------------------------------------------------------
    def run(self) -> tuple[dict, dict]:
        t0 = time.perf_counter()
        done_acts: set[str] = set()
        done_goals: set[str] = set()
        for k, pc in enumerate(self.task.partner):
            self.phase = "partner"
            self.decision, self.candidate = None, (None, self.t)
            base = self.base_inputs() | self._done_inputs(done_acts, done_goals)
            turn = self.watch(k, pc, base)
            if turn["recognised"] in self.by_name and self.task.task == "take_turns":
                done_acts.add(turn["recognised"])     # the partner showed it
            base = self.base_inputs() | self._done_inputs(done_acts, done_goals)
            self.phase = "robot"
            self.act(turn, base, done_acts, done_goals)
            blocks = np.asarray(turn.pop("blocks"))
            # tipped: past TIP_DEG (a lift may tilt a held block by up to ~22 deg; a block past
            # 45 deg is falling over)
            tip = np.nonzero(tilt_deg(blocks[:, 3:]) > TIP_DEG)[0]
            turn["t_tipped"] = int(turn["t_start"] + tip[0]) if len(tip) else None
            out = judge(blocks)
            turn["goal_reached"] = reached(self.goal_cfgs[self.task.goal], out, blocks) \
                if self.task.goal else None
            self.tl["turns"].append(turn)
        self.tl["steps"] = self.t
        self.tl["wall_s"] = round(time.perf_counter() - t0, 3)
        self.tl["real_time_x"] = round(self.t / self.env.cfg.control_hz / self.tl["wall_s"], 2)
        self.tl["reproduced"] = check(self.tl, self.task)
        h = torch.stack(self.fields_hist) if self.fields_hist else \
            torch.zeros(0, self.arch.N)
        history = {"fields": {n: h[:, s].numpy().copy() for n, s in self.arch.slices.items()},
                   "qpos": np.asarray(self.qpos_hist), "classes": np.asarray(self.classes_hist)}
        return self.tl, history


def check(tl: dict, task: TaskConfig) -> dict[str, bool]:
    """Each expectation of the task against the run."""
    e, res = task.expect, {}
    turns = tl["turns"]
    if e.decisions:
        res["decisions"] = merged([d["action"] for d in tl["decisions"]]) == e.decisions
    if e.enacted:
        res["enacted"] = [t.get("enacted") for t in turns if t.get("enacted")] == e.enacted \
            and all(t.get("cos", {}).get("reached") for t in turns if t.get("enacted"))
    if e.errors:
        res["errors"] = merged([x["goal"] for x in tl["errors"]]) == e.errors
    if e.novel is not None:
        res["novel"] = bool(tl["novel"]) == e.novel
    if e.goal_reached is not None:
        res["goal_reached"] = bool(turns and turns[-1]["goal_reached"]) == e.goal_reached
    if e.outcome:
        res["outcome"] = bool(turns) and turns[-1]["outcome"] == e.outcome
    if e.decided_before_hand_over is not None:
        first = next((d["t"] for d in tl["decisions"] if d["action"] != "warn"), None)
        hand = turns[0].get("t_hand_over") if turns else None
        res["decided_before_hand_over"] = (first is not None and hand is not None
                                           and first < hand) == e.decided_before_hand_over
    if e.warned_before_tip is not None:
        w = tl["warnings"][0]["t"] if tl["warnings"] else None
        tip = turns[0]["t_tipped"] if turns else None
        res["warned_before_tip"] = (w is not None and (tip is None or w < tip)) == \
            e.warned_before_tip
    return res
