"""A joint task at the bench (conf/task/*.yaml): what the demonstrator does, the task and the
shared goal, and what the architecture's logic says must happen (`expect`, asserted by the
tests and checked by `python -m apps.partner_report`).

Tasks: `imitate` (enact the intention the partner showed, once it is the robot's turn),
`complete` (enact the intention that reaches the shared goal among those sharing the partner's
first primitive, decided as soon as that is seen; Erlhagen 2014 Sec 5.1's anticipation at the
bench) and
`take_turns` (partner and robot take turns until every learned intention was shown once; the
robot never repeats one that was done).
"""

from __future__ import annotations

from dataclasses import dataclass, field

from robots.env import OFFSET_CM, VIEW_DEG, placement_problems
from robots.outcome import ACTIONS, PRIMITIVES

TASKS = ("imitate", "complete", "take_turns")


@dataclass
class PartnerConfig:
    does: str = "UL"              # an action (RK, ...) or its first primitive alone (R, U)
    view_deg: float = 0.0
    offset_cm: float = 0.0
    heeds_warning: bool = True    # stops (setting the block down) and hands over when warned
    occlude: list[int] = field(default_factory=list)   # [from, to] control steps hidden

    def validate(self, where: str) -> list[str]:
        p = []
        ok = self.does in ACTIONS or (len(self.does) == 1 and self.does in PRIMITIVES[:2])
        if not ok:
            p.append(f"{where}.does must be an action ({', '.join(ACTIONS)}) or a first "
                     f"primitive (R, U), got {self.does!r}")
        p += placement_problems(f"{where}.view_deg", [self.view_deg], VIEW_DEG)
        p += placement_problems(f"{where}.offset_cm", [self.offset_cm], OFFSET_CM)
        if self.occlude and (len(self.occlude) != 2 or not 0 <= self.occlude[0] <
                             self.occlude[1] <= 1000):
            p.append(f"{where}.occlude must be [from, to] control steps, 0 <= from < to, got "
                     f"{self.occlude}")
        return p


@dataclass
class ExpectConfig:
    """The architecture's logic for the task, checked against the run (empty / null: not
    checked). Decisions are the AEL winners in order, consecutive repeats merged."""
    decisions: list[str] = field(default_factory=list)
    enacted: list[str] = field(default_factory=list)     # intentions the robot carried out
    errors: list[str] = field(default_factory=list)      # EML: the partner's wrong goals
    novel: bool | None = None                            # the partner's action flagged novel
    goal_reached: bool | None = None                     # the shared goal, by the end
    outcome: str = ""             # the block's outcome at the end (robots.outcome.judge label)
    decided_before_hand_over: bool | None = None
    warned_before_tip: bool | None = None                # the warning before the block tips


@dataclass
class TaskConfig:
    name: str = ""
    description: str = ""
    paper: str = ""
    task: str = "imitate"
    goal: str = ""                # the shared goal: a conf/goal name (complete needs one)
    partner: list[PartnerConfig] = field(default_factory=lambda: [PartnerConfig()])
    needs: list[str] = field(default_factory=list)       # intentions the model must have
    unlearned: list[str] = field(default_factory=list)   # ... and must not have
    knockout: list[str] = field(default_factory=list)    # fields whose couplings are cut
    steps: int = 400              # most control steps a turn may take
    expect: ExpectConfig = field(default_factory=ExpectConfig)

    def validate(self, learned: list[str] | None = None, goals: list[str] | None = None,
                 fields: list[str] | None = None) -> list[str]:
        """Every problem, each naming its key; with the model's `learned` intentions, the
        known `goals` and the architecture's `fields` also whether the task fits them."""
        w = f"task {self.name or '<unnamed>'}"
        p = []
        if self.task not in TASKS:
            p.append(f"{w}: task must be one of {', '.join(TASKS)}, got {self.task!r}")
        if not self.partner:
            p.append(f"{w}: partner must list at least one turn")
        for i, pc in enumerate(self.partner):
            p += pc.validate(f"{w}: partner[{i}]")
        if self.task == "complete" and not self.goal:
            p.append(f"{w}: a complete task needs a shared goal")
        if goals is not None and self.goal and self.goal not in goals:
            p.append(f"{w}: unknown goal {self.goal!r}; goals: {', '.join(goals)}")
        if goals is not None:
            bad = [g for g in self.expect.errors if g not in goals]
            if bad:
                p.append(f"{w}: expect.errors names unknown goals {bad}; goals: "
                         f"{', '.join(goals)}")
        o = self.expect.outcome
        if o and not (len(o) == 2 and o[0] in "RU?" and o[1] in "KL?"):
            p.append(f"{w}: expect.outcome must be an outcome label (RK, U?, ...), got {o!r}")
        for a in self.needs + self.unlearned:
            if a not in ACTIONS:
                p.append(f"{w}: {a!r} in needs/unlearned is not an action ({', '.join(ACTIONS)})")
        if learned is not None:
            lack = [a for a in self.needs if a not in learned]
            if lack:
                p.append(f"{w}: needs {lack}, which the model has not learned (learned: "
                         f"{', '.join(learned)}; for RL: python train.py experiment=imitate_rl)")
            extra = [a for a in self.unlearned if a in learned]
            if extra:
                p.append(f"{w}: is about {extra} being unlearned, but the model has learned "
                         "them (use the first model, e.g. tests/data/regression)")
            for a in self.expect.enacted:
                if a not in learned:
                    p.append(f"{w}: expect.enacted names {a!r}, which the model has not "
                             f"learned (learned: {', '.join(learned)})")
            for a in self.expect.decisions:
                if a not in learned + ["warn"]:
                    p.append(f"{w}: expect.decisions names {a!r}, not a learned intention "
                             "nor warn")
        if fields is not None:
            bad = [f for f in self.knockout if f not in fields]
            if bad:
                p.append(f"{w}: knockout names unknown fields {bad}")
        if not 10 <= self.steps <= 2000:
            p.append(f"{w}: steps must be in 10..2000, got {self.steps}")
        return p


def load_task(path) -> TaskConfig:
    """conf/task/<name>.yaml as a TaskConfig, every key type-checked (runio.checks.build)."""
    from pathlib import Path

    import yaml

    from runio.checks import build

    path = Path(path)
    try:
        raw = yaml.safe_load(path.read_text())
    except (OSError, yaml.YAMLError) as e:
        raise ValueError(f"{path}: cannot read ({' '.join(str(e).split())})") from e
    problems: list[str] = []
    cfg = build(TaskConfig, raw, "task", problems)
    if problems:
        raise ValueError(f"{path}: " + "; ".join(problems))
    return cfg
