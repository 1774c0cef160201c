"""NARLE's functional systems network on the HOAP-3 (`selector.fsn_task`): the behaviours are the
learned MTRNN intentions of the shipped imitation model (RK, UK, UL, RL), executed in the
simulator; the condition of satisfaction is goal `left`'s outcome predicate, read online. The
FSN keeps the one intention whose attempt reached the goal and replays it without learning.
(Not yet: a perturbation that breaks the learned intention and the alternative it learns; see
docs/dnf.md.)"""

from pathlib import Path

import pytest

from dnf.fsn import FSN, FSNConfig
from dnf.functional_system import FSConfig
from mtrnn.brain import Brain
from selector.fsn_task import Hoap3Task

ROOT = Path(__file__).resolve().parent.parent


@pytest.mark.parametrize("seed", [1, 4])    # seed 1 tries UK first, seed 4 UL
def test_the_fsn_learns_an_intention_that_reaches_left_and_replays_it(seed):
    brain = Brain.from_run(ROOT / "tests" / "data" / "imitation")
    task = Hoap3Task(brain, "left", seed=seed)
    fsn = FSN(FSNConfig(fs=FSConfig(tau=task.tau), seed=seed, max_steps=20 * task.tau),
              task.actions, goal="left")
    first = fsn.run(task)
    assert first.reached and len(first.learned) == 1 and len(fsn.learned) == 1
    (problem, action, goal), = first.learned
    assert (problem, goal) == ("home", "left") and action in ("RL", "UL")
    tried = [a for a, _, _ in task.attempts]
    assert tried[-1] == action and set(tried[:-1]) <= {"RK", "UK"}   # the rest discarded
    assert first.discarded == len(tried) - 1
    again = fsn.run(task, learn=False)
    assert again.reached and again.used == [("home", action, "left")] and not again.failures
