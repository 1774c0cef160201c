"""NARLE's functional systems network on the HOAP-3 (`selector.fsn_task`): the behaviours are the
learned MTRNN intentions of the shipped imitation model (RK, UK, UL, RL), executed in the
simulator; the condition of satisfaction is goal `left`'s outcome predicate, read online. The
FSN learns an intention that reaches the goal; when the block is moved to -5 cm, where RL's
carry falls short and UL still works (measured: 2/2 each), the learned RL's FS times out, UL is
learned as the alternative, and back at the taught place the old FS is used again."""

from pathlib import Path

import pytest

from dnf.fsn import FSN, FSNConfig
from dnf.functional_system import FSConfig
from mtrnn.brain import Brain
from selector.fsn_task import Hoap3Task

ROOT = Path(__file__).resolve().parent.parent


@pytest.mark.slow
def test_the_fsn_learns_an_intention_for_left_and_an_alternative_when_it_fails():
    brain = Brain.from_run(ROOT / "tests" / "data" / "imitation")
    task = Hoap3Task(brain, "left", offset_cm=0.0, seed=0)
    fsn = FSN(FSNConfig(fs=FSConfig(tau=task.tau), seed=0, max_steps=20 * task.tau),
              task.actions, goal="left")
    first = fsn.run(task)
    assert first.reached and len(first.learned) == 1
    (_, learned, _), = first.learned
    assert learned in ("RL", "UL")
    assert all(a in ("RK", "UK") for a, _, _ in task.attempts[:-1])  # the others were discarded
    assert learned == "RL", "this scenario's perturbation breaks RL (seed 0 learns RL first)"

    task.offset_cm = -5.0                                  # the perturbation of the block
    detour = fsn.run(task)
    assert detour.reached
    assert detour.failures == [("home", "RL", "left")]      # the FS timed out
    assert [a for _, a, _ in detour.learned] == ["UL"]      # one alternative
    assert [fs.action for fs in fsn.learned] == ["RL", "UL"]   # both kept

    task.offset_cm = 0.0                                   # back where RL works
    again = fsn.run(task, learn=False)
    assert again.reached and not again.failures
    assert again.used == [("home", "RL", "left")]           # the old FS, reused
    task.offset_cm = -5.0
    around = fsn.run(task, learn=False)                    # and the alternative, reused
    assert around.reached and around.used == [("home", "UL", "left")]
