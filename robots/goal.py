"""Goal states for planning, produced by the simulator (Arie et al. 2011 Sec 3.2.3).

A goal says where the block is (offset along the bench, height above it, lying or standing)
with the robot at home; the simulator puts it there, lets the neck settle on it and returns the
observation (P, Vd, Vv) the robot would have. `hold: true` keeps the block where the goal says
(kinematically) while the neck settles, for goals no physical rest state gives (a block in the
air). `success` is the check an executed plan must pass, on the world's outcome: the second
primitive's label (K, L) and/or an end region.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from robots.env import BLOCK_HOME, Hoap3Env, Observation, _quat_mul
from robots.outcome import Outcome
from runio.checks import is_real


@dataclass
class GoalConfig:
    name: str = "left"
    description: str = ""
    block_x: float = 0.12         # world x of the block (away from the robot)
    block_y: float = 0.054        # world y (left is +y; the block starts at 0.017)
    yaw_deg: float = 14.0         # turn about the vertical (the taught L leaves it at ~14 deg)
    block_lift: float = 0.0       # height above resting on the bench (m)
    lying: bool = False           # on its side, tipped over towards -y
    hold: bool = False            # keep the block at the goal pose while settling
    settle_steps: int = 20        # control steps with the arms at home for the neck to settle
    success: dict[str, Any] = field(default_factory=lambda: {"second": "L"})

    def validate(self) -> list[str]:
        p = []
        if not -0.1 <= self.block_y <= 0.12 or not 0.05 <= self.block_x <= 0.25:
            p.append(f"goal {self.name}: block_x, block_y ({self.block_x}, {self.block_y}) is "
                     "off the bench (x in [0.05, 0.25], y in [-0.1, 0.12] m)")
        if not 0 <= self.block_lift <= 0.2:
            p.append(f"goal {self.name}: block_lift must be in [0, 0.2] m, got "
                     f"{self.block_lift}")
        if not 1 <= self.settle_steps <= 1000:
            p.append(f"goal {self.name}: settle_steps must be in 1..1000, got "
                     f"{self.settle_steps}")
        bad = set(self.success) - {"second", "first", "min_y", "max_y"}
        if bad:
            p.append(f"goal {self.name}: unknown success keys {sorted(bad)}; "
                     "known: first, second, min_y, max_y")
        for k, allowed in (("first", ("R", "U")), ("second", ("K", "L"))):
            if k in self.success and self.success[k] not in allowed:
                p.append(f"goal {self.name}: success.{k} must be one of {', '.join(allowed)}, "
                         f"got {self.success[k]!r}")
        for k in ("min_y", "max_y"):
            if k in self.success and not is_real(self.success[k]):
                p.append(f"goal {self.name}: success.{k} must be a number (m), got "
                         f"{self.success[k]!r}")
        return p


def goal_observation(goal: GoalConfig, env: Hoap3Env | None = None) -> Observation:
    """The robot's observation of the goal state, from the simulator."""
    problems = goal.validate()
    if problems:
        raise ValueError("; ".join(problems))
    env = env or Hoap3Env()
    env.reset()
    d, b = env.data, env.scene.block_qpos
    half_h = 0.04 if not goal.lying else 0.02
    pos = np.array([goal.block_x, goal.block_y, BLOCK_HOME[2] - 0.04 + half_h + goal.block_lift])
    yaw = np.deg2rad(goal.yaw_deg) / 2
    quat = np.array([np.cos(yaw), 0, 0, np.sin(yaw)])
    if goal.lying:  # tipped over towards -y: a quarter turn about the x axis, after the yaw
        quat = _quat_mul(quat, np.array([np.cos(np.pi / 4), np.sin(np.pi / 4), 0, 0]))

    def place():
        d.qpos[b:b + 3], d.qpos[b + 3:b + 7] = pos, quat
        d.qvel[env.scene.block_qvel:env.scene.block_qvel + 6] = 0

    place()
    obs = env.step()
    for _ in range(goal.settle_steps):
        if goal.hold:
            place()
        obs = env.step()
    return obs


def reached(goal: GoalConfig, outcome: Outcome, block: np.ndarray) -> bool:
    """Whether an executed plan's outcome passes the goal's success check."""
    s = goal.success
    ok = True
    if "first" in s:
        ok &= outcome.first == s["first"]
    if "second" in s:
        ok &= outcome.second == s["second"]
    if "min_y" in s:
        ok &= float(block[-1, 1]) >= float(s["min_y"])
    if "max_y" in s:
        ok &= float(block[-1, 1]) <= float(s["max_y"])
    if goal.hold or goal.block_lift > 0:
        ok &= float(block[-1, 2] - block[0, 2]) >= goal.block_lift * 0.5
    return bool(ok)
