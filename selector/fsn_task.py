"""The HOAP-3 as the task of NARLE's functional systems network (`dnf.fsn`): the behaviours are
the learned MTRNN intentions, their condition of satisfaction a goal's outcome predicate
(`conf/goal/*.yaml`, `robots.goal.reached` on `robots.outcome.judge` of the block's course so
far), evaluated at every control step.

The task's state is the goal's name once its predicate holds, else `home`. A behaviour is one
attempt: `begin(action)` puts the scene back (the block at `offset_cm`: the experimenter resets
it) and starts the intention's sensory-guided execution (`mtrnn.execute.Actor`); each
`step(action)` is one control step of it; after the intention's taught length the attempt is
over and the robot waits, so an attempt that never satisfies the goal leaves the state `home`
and the FS that ran it times out. `knock` (`KnockConfig`, settable between episodes) is a
perturbation of the block that makes an intention that lifts it high fail. `dnf/` itself stays
free of `mtrnn/` and `robots/`: this module is the bridge.

    task = Hoap3Task(Brain.from_run("outputs/latest"), "left")
    fsn = FSN(FSNConfig(fs=FSConfig(tau=task.tau)), task.actions, goal="left")
    fsn.run(task)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import torch

from mtrnn.brain import Brain
from mtrnn.execute import FEEDBACK, LEAD, NOISE, Actor, target
from mtrnn.threads import torch_threads
from robots.env import EnvConfig, Hoap3Env
from robots.goal import reached
from robots.outcome import judge
from selector.intentions import load_goal

HOME = "home"


@dataclass
class KnockConfig:
    """The perturbation of the block: an experimenter knocks it over (a torque about the bench's
    y axis for one control step, the grasp letting go) once per attempt, the first time it is
    lifted more than `above_cm` above where it rested. It hits any intention that lifts the
    block that high: with the shipped model U (about 4.8 cm), not R (2 cm) nor L (1.5 cm)."""
    above_cm: float = 3.0
    torque_nm: float = 0.5


class Hoap3Task:
    def __init__(self, brain: Brain, goal: str, offset_cm: float = 0.0, noise: float = NOISE,
                 seed: int = 0, feedback=FEEDBACK, lead: float = LEAD,
                 knock: KnockConfig | None = None):
        self.brain, self.goal_name = brain, goal
        self.goal = load_goal(goal)
        self.actions = list(brain.actions)
        self.offset_cm, self.feedback, self.lead = offset_cm, feedback, lead
        self.env = Hoap3Env(EnvConfig(obs_noise=noise, act_noise=noise, seed=seed))
        self.knock = knock                # the perturbation in force (None: none); may change
        self.attempts: list[tuple[str, float, str]] = []    # (action, offset, outcome label)
        self.knocks = 0                   # attempts the perturbation hit
        self._seed = seed
        self.state = HOME
        self._left = 0

    @property
    def tau(self) -> int:
        """A behaviour's expected duration for the FSs: the longest taught intention."""
        return max(self.brain.lengths.values()) + 2

    def reset(self) -> str:
        self.state, self._left = HOME, 0
        return self.state

    def begin(self, action: str) -> None:
        """A new attempt of `action` from a scene put back as it was."""
        self._seed += 1
        self.obs = self.env.reset(offset_cm=self.offset_cm, mode="self", seed=self._seed)
        self.actor = Actor(self.brain, self.brain.is_of(action), self.obs, self.feedback)
        self.block = [self.obs.block]
        self._knocked = False
        self.action, self._left = action, self.brain.lengths[action] - 1
        self.state = HOME

    def step(self, action: str) -> str:
        if self._left <= 0 or action != getattr(self, "action", None):
            return self.state
        with torch_threads(1), torch.no_grad():
            p_hat = self.actor.predict(self.obs)
        self.obs = self.env.step_scaled(target(p_hat, self.obs.P, self.lead))
        self.block.append(self.obs.block)
        k = self.knock
        if k is not None and not self._knocked and \
                self.obs.block[2] - self.block[0][2] > k.above_cm / 100:
            self.env.knock(torque_nm=(0.0, k.torque_nm, 0.0))
            self._knocked = True
            self.knocks += 1
        self._left -= 1
        block = np.asarray(self.block)
        outcome = judge(block)
        if reached(self.goal, outcome, block):
            self.state, self._left = self.goal_name, 0
        if self._left == 0:
            self.attempts.append((action, self.offset_cm, outcome.label))
        return self.state
