"""The learned intentions of a trained model, as the fields need them: each action's name, its
two primitives, the shared goals it reaches, its IS, how long it was taught and the step at
which its first primitive ends in the robot's own imagery (where a robot taking over an action
joins it).

The goals are `conf/goal/*.yaml` (`robots.goal.GoalConfig`). An intention reaches a goal when
the teacher's own demonstrations of that action (`data/demos`, self mode, every taught offset)
pass the goal's success check (`robots.goal.reached`, on the block's recorded course), so the
world decides, not the action's name; without such a demonstration, when the goal's check of
the first and second primitive (`first`, `second`) passes on the action's name.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import torch

from mtrnn.brain import Brain
from mtrnn.classify import split_points
from robots.demos import load_demos
from robots.goal import GoalConfig, reached
from robots.outcome import judge

ROOT = Path(__file__).resolve().parent.parent
GOALS = ROOT / "conf" / "goal"
DEMOS = ROOT / "data" / "demos"


def load_goal(name: str) -> GoalConfig:
    """conf/goal/<name>.yaml as a GoalConfig; one error naming the known goals otherwise."""
    from omegaconf import OmegaConf
    from omegaconf.errors import OmegaConfBaseException

    path = GOALS / f"{name}.yaml"
    known = sorted(p.stem for p in GOALS.glob("*.yaml"))
    if not path.is_file():
        raise ValueError(f"unknown goal {name!r}; goals: {', '.join(known)}")
    try:
        return OmegaConf.to_object(OmegaConf.merge(OmegaConf.structured(GoalConfig),
                                                   OmegaConf.load(path)))
    except OmegaConfBaseException as e:
        raise ValueError(f"{path}: {e}".splitlines()[0]) from e


def goals() -> dict[str, GoalConfig]:
    return {p.stem: load_goal(p.stem) for p in sorted(GOALS.glob("*.yaml"))}


def reaches(action: str, goal: GoalConfig, taught: list | None = None) -> bool:
    """Whether `action` reaches `goal`: all its `taught` self demonstrations pass the goal's
    check (see the module docstring), or, without any, its name does."""
    if taught:
        return all(reached(goal, judge(d.block), d.block) for d in taught)
    s = goal.success
    return (s.get("first", action[0]) == action[0]) and (s.get("second", action[1]) == action[1])


@dataclass
class Intention:
    name: str
    first: str
    second: str
    goals: list[str]          # the shared goals it reaches
    is_value: torch.Tensor
    steps: int                # its taught length
    midpoint: int             # step of its own imagery where the first primitive ends


def intentions(brain: Brain, goal_cfgs: dict[str, GoalConfig] | None = None,
               demos: Path | str = DEMOS) -> list[Intention]:
    """The brain's learned intentions, in its action order (`brain.actions`)."""
    goal_cfgs = goal_cfgs if goal_cfgs is not None else goals()
    taught = {a: [] for a in brain.actions}
    if (Path(demos) / "index.json").is_file():
        for d in load_demos(demos, modes=("self",)):
            if d.action in taught:
                taught[d.action].append(d)
    out = []
    for a in brain.actions:
        img = brain.imagine(brain.is_of(a)[None], steps=brain.lengths[a])
        pts = split_points(img["P"][0], brain.classifier.home, brain.classifier.cfg.still)
        mid = pts[1] if pts else brain.lengths[a] // 2
        out.append(Intention(a, a[0], a[1],
                             [g for g, c in goal_cfgs.items() if reaches(a, c, taught[a])],
                             brain.is_of(a), brain.lengths[a], int(mid)))
    return out
