"""The HOAP-3 as the task of NARLE's functional systems network (`dnf.fsn`): the behaviours are
the learned MTRNN intentions, their condition of satisfaction a goal's outcome predicate
(`conf/goal/*.yaml`, `robots.goal.reached` on `robots.outcome.judge` of the block's course so
far), evaluated at every control step.

The task's state is the goal's name once its predicate holds, else `home`. A behaviour is one
attempt: `begin(action)` puts the scene back (the block at `offset_cm`: the experimenter resets
it) and starts the intention's sensory-guided execution (`mtrnn.execute.Actor`); each
`step(action)` is one control step of it; after the intention's taught length the attempt is
over and the robot waits, so an attempt that never satisfies the goal leaves the state `home`
and the FS that ran it times out. `dnf/` itself stays free of `mtrnn/` and `robots/`: this
module is the bridge.

    task = Hoap3Task(Brain.from_run("outputs/latest"), "left")
    fsn = FSN(FSNConfig(fs=FSConfig(tau=task.tau)), task.actions, goal="left")
    fsn.run(task)
"""

from __future__ import annotations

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


class Hoap3Task:
    def __init__(self, brain: Brain, goal: str, offset_cm: float = 0.0, noise: float = NOISE,
                 seed: int = 0, feedback=FEEDBACK, lead: float = LEAD):
        self.brain, self.goal_name = brain, goal
        self.goal = load_goal(goal)
        self.actions = list(brain.actions)
        self.offset_cm, self.feedback, self.lead = offset_cm, feedback, lead
        self.env = Hoap3Env(EnvConfig(obs_noise=noise, act_noise=noise, seed=seed))
        self.attempts: list[tuple[str, float, str]] = []    # (action, offset, outcome label)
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
        self.action, self._left = action, self.brain.lengths[action] - 1
        self.state = HOME

    def step(self, action: str) -> str:
        if self._left <= 0 or action != getattr(self, "action", None):
            return self.state
        with torch_threads(1), torch.no_grad():
            p_hat = self.actor.predict(self.obs)
        self.obs = self.env.step_scaled(target(p_hat, self.obs.P, self.lead))
        self.block.append(self.obs.block)
        self._left -= 1
        block = np.asarray(self.block)
        outcome = judge(block)
        if reached(self.goal, outcome, block):
            self.state, self._left = self.goal_name, 0
        if self._left == 0:
            self.attempts.append((action, self.offset_cm, outcome.label))
        return self.state
