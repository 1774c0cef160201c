"""A joint-action scenario: the world at the start, the partner's script, what the papers report
(`expect`), run through the DNF architecture with the robot in the loop.

`run(cfg)` returns the timeline (decisions with speech, face and inferred emotion; the acts
done; errors detected; the partner's events; sub-goals achieved; the task time) and the field
history, of which every figure is a function.
"""

from __future__ import annotations

import time
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np
import torch

from dnf.architecture import Architecture
from dnf.config import ArchitectureConfig, load
from joint.partner import AUS, Partner, StepConfig
from joint.plan import with_plan
from joint.robot import Robot, RobotConfig
from joint.world import SECTIONS, World, WorldConfig
from runio.checks import build, read_yaml
from runio.process import flush_denormals

ROOT = Path(__file__).resolve().parent.parent
ARCHITECTURE = ROOT / "conf" / "dnf" / "joint_action.yaml"
#: The most Euler steps a run may take, and the most memory its field history may hold: the
#: longest shipped scenario (Silva 2016 Experiment 4) takes ~4,000 steps of ~0.8 MB each at 0.05 s.
MAX_STEPS = 200_000
MAX_HISTORY_BYTES = 2 << 30


def budget_problems(end_s: float, dt_s: float, arch: ArchitectureConfig,
                    record: bool = True) -> list[str]:
    """Whether a run of `end_s` seconds in steps of `dt_s` fits the step and memory limits
    (a run far beyond them would run for hours or fail allocating its history)."""
    if not 0 < dt_s <= 1:
        return [f"dt_s must be in (0, 1] seconds per step, got {dt_s}"]
    if not end_s > 0:
        return [f"scenario.end_s must be > 0, got {end_s}"]
    steps = end_s / dt_s
    neurons = sum(f.size for f in arch.fields)
    if steps < 10:
        return [f"scenario.end_s / dt_s = {end_s:g} / {dt_s:g}: fewer than 10 steps"]
    if steps > MAX_STEPS:
        return [f"scenario.end_s / dt_s = {end_s:g} / {dt_s:g} = {steps:.3g} steps, more than "
                f"{MAX_STEPS} (raise dt_s or shorten the scenario)"]
    if record and steps * neurons * 4 > MAX_HISTORY_BYTES:
        return [f"the field history of {steps:.0f} steps x {neurons} neurons would take "
                f"{steps * neurons * 4 / 2**30:.1f} GiB, more than "
                f"{MAX_HISTORY_BYTES / 2**30:.0f} GiB (raise dt_s or shorten the scenario)"]
    return []


@dataclass
class ExpectConfig:
    """What the paper reports, checked against the run (consecutive repeats merged)."""
    decisions: list[str] = field(default_factory=list)
    errors: list[str] = field(default_factory=list)        # "kind:what" in order, e.g.
    expressions: list[str] = field(default_factory=list)   # "execution:col3"; robot faces
    emotions: list[str] = field(default_factory=list)      # the partner's, as inferred (ESL)
    not_decided: list[str] = field(default_factory=list)   # acts that must never be chosen
    complete: bool | None = None


@dataclass
class ScenarioConfig:
    name: str = ""
    paper: str = ""                 # where the papers report it
    description: str = ""
    world: WorldConfig = field(default_factory=WorldConfig)
    partner: list[StepConfig] = field(default_factory=list)
    done_when: str = ""             # lower | all: the task time is when that section is built
    end_s: float = 60.0             # longest run
    tail_s: float = 1.0             # run on this long after the task is done
    figures: list[str] = field(default_factory=lambda: ["AOL_hand", "ASHA", "IL", "CSGL_next",
                                                        "AEHA"])
    expect: ExpectConfig = field(default_factory=ExpectConfig)

    def validate(self, arch: ArchitectureConfig) -> list[str]:
        w = f"scenario {self.name or '<unnamed>'}"
        p = self.world.validate(f"{w}: world")
        for a in self.world.face or []:
            if a not in AUS:
                p.append(f"{w}: world.face: unknown action unit {a!r}; known {', '.join(AUS)}")
        acts = arch.field("AEHA").populations
        faces = arch.field("AEFA").populations
        for i, s in enumerate(self.partner):
            p += s.validate(f"{w}: partner[{i}] ({s.do})", acts, faces)
        if self.done_when and self.done_when not in SECTIONS:
            p.append(f"{w}: done_when must be one of {', '.join(SECTIONS)} or empty")
        names = [f.name for f in arch.fields]
        for f in self.figures:
            if f not in names:
                p.append(f"{w}: figures: unknown field {f!r}")
        for key in ("decisions", "not_decided"):
            for a in getattr(self.expect, key):
                if a not in acts:
                    p.append(f"{w}: expect.{key}: {a!r} is not an AEHA action; actions: "
                             f"{', '.join(acts)}")
        for e in self.expect.errors:
            kind, _, x = e.partition(":")
            fld = {"intention": "EML_intention", "means": "EML_means",
                   "execution": "EML_execution"}.get(kind)
            if fld is None or x not in arch.field(fld).populations:
                p.append(f"{w}: expect.errors: {e!r} is not kind:population of an EML field")
        for e in self.expect.expressions:
            if e not in faces:
                p.append(f"{w}: expect.expressions: {e!r} is not one of {', '.join(faces)}")
        emos = arch.field("ESL").populations
        for e in self.expect.emotions:
            if e not in emos:
                p.append(f"{w}: expect.emotions: {e!r} is not one of {', '.join(emos)}")
        if self.end_s <= 0:
            p.append(f"{w}: end_s must be > 0")
        if self.tail_s < 0:
            p.append(f"{w}: tail_s must be >= 0, got {self.tail_s}")
        return p


def merged(seq: list[str]) -> list[str]:
    out: list[str] = []
    for s in seq:
        if not out or out[-1] != s:
            out.append(s)
    return out


def check(timeline: dict, expect: ExpectConfig) -> dict[str, bool]:
    """Each reported result of the paper against the run."""
    res = {}
    if expect.decisions:
        res["decisions"] = merged([d["action"] for d in timeline["decisions"]]) == \
            expect.decisions
    if expect.errors:
        res["errors"] = merged([f"{e['kind']}:{e['what']}" for e in timeline["errors"]]) == \
            expect.errors
    if expect.expressions:
        got = merged([e["expression"] for e in timeline["expressions"] if e["expression"]])
        res["expressions"] = got == expect.expressions
    if expect.emotions:
        got = merged([e["emotion"] for e in timeline["emotions"] if e["emotion"]])
        res["emotions"] = got == expect.emotions
    if expect.not_decided:
        res["not_decided"] = not {d["action"] for d in timeline["decisions"]} & \
            set(expect.not_decided)
    if expect.complete is not None:
        res["complete"] = bool(timeline["complete"]) == expect.complete and \
            not timeline["order_violations"]
    return res


def run(cfg: ScenarioConfig, robot_cfg: RobotConfig | None = None,
        arch_cfg: ArchitectureConfig | None = None, dt_s: float = 0.05, seed: int = 0,
        record: bool = True, plan: dict[str, tuple[str, ...]] | None = None
        ) -> tuple[dict, dict[str, np.ndarray] | None]:
    """`plan`: an assembly plan swapped in for the shipped one (`joint.plan.with_plan`), in the
    architecture and in the world's order check."""
    t0 = time.perf_counter()
    flush_denormals()
    arch_cfg = arch_cfg or load(ARCHITECTURE)
    if plan is not None:
        arch_cfg = with_plan(arch_cfg, plan)
    robot_cfg = robot_cfg or RobotConfig()
    problems = cfg.validate(arch_cfg) + robot_cfg.validate() + \
        budget_problems(cfg.end_s, dt_s, arch_cfg, record)
    if problems:
        raise ValueError("; ".join(problems))
    arch = Architecture(arch_cfg, seed=seed)
    world = World(cfg.world, plan)
    partner = Partner(cfg.partner, world, face=cfg.world.face)
    robot = Robot(arch, world, partner, robot_cfg)
    n = int(round(cfg.end_s / dt_s))
    hist = torch.empty(n, arch.N, dtype=arch.dtype) if record else None
    t_done = None
    k = 0
    for k in range(n):
        t = k * dt_s
        partner.step(t, robot)
        robot.perceive(t)
        arch.step()
        if record:
            hist[k] = arch.u
        robot.act(t)
        if t_done is None and cfg.done_when and world.complete(cfg.done_when) \
                and robot.action is None:
            t_done = t
        if t_done is not None and t >= t_done + cfg.tail_s:
            break
    steps = k + 1
    timeline = {
        "scenario": cfg.name, "paper": cfg.paper, "description": cfg.description,
        "decisions": robot.decisions, "done": robot.done, "errors": robot.errors,
        "expressions": robot.expressions, "emotions": robot.emotions,
        "partner": partner.events, "achieved": world.log,
        "complete": world.complete(cfg.done_when) if cfg.done_when else None,
        "task_time_s": None if t_done is None else round(t_done, 2),
        "order_violations": world.order_violations(),
        "end_s": round(steps * dt_s, 2), "dt_s": dt_s, "steps": steps,
        "wall_s": round(time.perf_counter() - t0, 3),
        "expect": asdict(cfg.expect),
    }
    timeline["reproduced"] = check(timeline, cfg.expect)
    history = None
    if record:
        h = hist[:steps]
        history = {name: h[:, s].numpy().copy() for name, s in arch.slices.items()}
    return timeline, history


def load_scenario(path: str | Path) -> ScenarioConfig:
    """A conf/scenario/*.yaml file as a ScenarioConfig, every key type-checked by the
    dataclasses' annotations (`runio.checks.build`): an unknown key, a wrong type or NaN is one
    clear error naming the key. (Composed by joint.py through Hydra, the same file gets
    OmegaConf's conversions instead, which read 7 as true for a bool; the values are checked
    alike by `ScenarioConfig.validate`.)"""
    path = Path(path)
    raw = read_yaml(path)
    problems: list[str] = []
    cfg = build(ScenarioConfig, raw, "scenario", problems)
    if problems:
        raise ValueError(f"{path}: " + "; ".join(problems))
    return cfg
