"""A functional systems network (FSN) that learns goal-directed sequences of behaviours
(Sandamirskaya et al., NARLE, Fig 6 and "Sequence learning with FSN"; Komarov et al. 2010).

- A **motivational FS** is on while the task's goal state is not reached; it pre-activates
  every learned FS (their problem neurons need the motivation and their stored state).
- A **learned FS** steps in when the state it stored is seen: its action neuron runs its
  behaviour until its goal neuron sees the state it expects (the behaviour's condition of
  satisfaction), or until its delayed collateral flags a failure after tau steps
  (`dnf.functional_system`). When several match, the one kept first goes first (ties broken
  by Eq 3's noise sigma); one that failed at this visit of the state waits.
- With **no FS to act**, learning starts: a **tentative FS** stores the current state and
  tries an action at random (seeded). It is kept, with the state its action produced as its
  goal, when that state is the motivation's goal or a learned FS's problem state; otherwise it
  is discarded and a new tentative FS starts from the state there is. So a chain s0 -> ... ->
  sn is learned backwards from the goal, one FS per transition.
- After a **failed prediction** (a learned FS timed out and no other stepped in), learning
  starts again at that state: an alternative FS is learned, and the old one is kept; it is
  reused when its transition works again.
- **From one demonstration**: the demonstrated steps are cut into behaviours at their
  condition-of-satisfaction events; each (start state, action, end state) is a tentative FS,
  integrated from the last (it reaches the goal) back to the first (its end is the problem of
  the one learned just before).

The FSN runs behaviours through a task object with `reset() -> state`, `state` and
`step(action) -> state` (one step of the behaviour; its state changes when the behaviour
completes), and optionally `begin(action)`, called when an FS starts its behaviour. States
are compared by equality (hashable), e.g. the outcome predicate that a behaviour's condition
of satisfaction reads (`selector.fsn_task`: the HOAP-3).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from dnf.functional_system import FSConfig, FunctionalSystem


@dataclass
class FSNConfig:
    fs: FSConfig = field(default_factory=FSConfig)
    max_steps: int = 2000        # an episode's step budget
    seed: int = 0


@dataclass
class Episode:
    reached: bool
    steps: int
    used: list[tuple] = field(default_factory=list)       # (problem, action, goal) of each FS run
    learned: list[tuple] = field(default_factory=list)    # FSs kept in this episode
    discarded: int = 0
    failures: list[tuple] = field(default_factory=list)   # learned FSs that timed out
    # every step an FS ran: (step, "problem-action->goal" ("?" for a tentative FS), U_p, U_a,
    # U_g), the history its space-time picture is drawn from
    trace: list[tuple] = field(default_factory=list)


def label(fs: FunctionalSystem) -> str:
    """An FS by its problem, action and goal ("?": a tentative FS's goal is not known yet)."""
    return f"{fs.problem}-{fs.action}->{'?' if fs.goal is None else fs.goal}"


class FSN:
    def __init__(self, cfg: FSNConfig, actions: list, goal):
        problems = cfg.fs.validate("fsn.fs")
        if not actions:
            problems.append("fsn: no actions to choose from")
        if problems:
            raise ValueError("; ".join(problems))
        self.cfg, self.actions, self.goal = cfg, list(actions), goal
        self.rng = np.random.default_rng(cfg.seed)
        self.learned: list[FunctionalSystem] = []     # in the order they were kept

    def _new(self, problem, action, goal=None) -> FunctionalSystem:
        return FunctionalSystem(self.cfg.fs, problem, action, goal, self.rng)

    def _integrates(self, state) -> bool:
        """The rule that keeps a tentative FS: its outcome is the goal or a learned problem."""
        return state == self.goal or any(fs.problem == state for fs in self.learned)

    def run(self, task, learn: bool = True) -> Episode:
        """One episode from `task.reset()` until the goal (or the step budget)."""
        state = task.reset()
        ep = Episode(reached=False, steps=0)
        waiting: set[int] = set()          # learned FSs that failed at this visit of the state
        tried: set = set()                 # actions a tentative FS tried here and lost
        visit = state
        while ep.steps < self.cfg.max_steps:
            if state == self.goal:
                ep.reached = True
                break
            if state != visit:
                waiting, tried, visit = set(), set(), state
            fs = self._choose(state, waiting)
            if fs is not None:
                outcome = self._execute(fs, task, ep)
                if fs.failed:
                    waiting.add(id(fs))
                    ep.failures.append((fs.problem, fs.action, fs.goal))
                else:
                    ep.used.append((fs.problem, fs.action, fs.goal))
                state = outcome
                continue
            if not learn:
                break
            options = [a for a in self.actions if a not in tried] or self.actions
            action = options[int(self.rng.integers(len(options)))]
            tentative = self._new(state, action)
            outcome = self._execute(tentative, task, ep)
            if outcome != state and self._integrates(outcome):
                tentative.goal = outcome
                tentative.reset()
                self.learned.append(tentative)
                ep.learned.append((state, action, outcome))
            else:
                ep.discarded += 1
                if outcome == state:
                    tried.add(action)
            state = outcome
        return ep

    def _choose(self, state, waiting: set[int]) -> FunctionalSystem | None:
        """The learned FS whose problem neuron wins at `state` (None: none matches)."""
        best, best_v = None, -np.inf
        for fs in self.learned:
            if fs.problem != state or id(fs) in waiting:
                continue
            v = 1.0 + (self.cfg.fs.sigma * float(self.rng.standard_normal())
                       if self.cfg.fs.sigma else 0.0)
            if v > best_v:
                best, best_v = fs, v
        return best

    def _execute(self, fs: FunctionalSystem, task, ep: Episode):
        """Run `fs` from its problem neuron's recognition until its action neuron is off; a
        tentative FS (no goal yet) stops at the behaviour's condition of satisfaction, the
        first change of state."""
        fs.reset()
        if hasattr(task, "begin"):             # a behaviour that sets itself up (a robot's)
            task.begin(fs.action)
        start = task.state
        state = start
        while ep.steps < self.cfg.max_steps:
            goal = float(state == fs.goal) if fs.goal is not None else float(state != start)
            fs.step(match=float(state == fs.problem), goal=goal,
                    motivation=float(state != self.goal))
            ep.trace.append((ep.steps, label(fs), fs.U_p, fs.U_a, fs.U_g))
            if fs.on and state == start:       # the behaviour ends at its CoS: the change
                state = task.step(fs.action)
            elif fs.t_on is not None:          # it ran and is off: done or failed
                return state
            ep.steps += 1
        return state

    def learn_from_demonstration(self, states: list, actions: list, cos: list[bool]) -> list:
        """One demonstration: per step the state, the action shown and whether a behaviour's
        condition of satisfaction fired. Cut at the CoS events, integrated from the last
        behaviour back; returns the FSs kept, (problem, action, goal), in that order."""
        segments, start = [], 0
        for t, event in enumerate(cos):
            if event:
                segments.append((states[start], actions[t], states[t]))
                start = t
        kept = []
        for problem, action, goal in reversed(segments):
            if problem != goal and self._integrates(goal):
                fs = self._new(problem, action, goal)
                self.learned.append(fs)
                kept.append((problem, action, goal))
        return kept
