"""NARLE's functional systems network on the HOAP-3 (`selector.fsn_task`, `selector.fsn_app`):
the behaviours are the learned MTRNN intentions of the shipped imitation model (RK, UK, UL,
RL), executed in the simulator; the condition of satisfaction is goal `left`'s outcome
predicate, read online. The FSN keeps an intention whose attempt reached the goal and replays
it; when a perturbation of the block (knocked over once lifted above 3 cm) makes it fail, its
FS times out, an alternative is learned, and both are kept and reused."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

from dnf.fsn import FSN, FSNConfig
from dnf.functional_system import FSConfig
from mtrnn.brain import Brain
from selector.fsn_task import Hoap3Task, KnockConfig

ROOT = Path(__file__).resolve().parent.parent
MODEL = ROOT / "tests" / "data" / "imitation"


def fsn_for(task, seed):
    return FSN(FSNConfig(fs=FSConfig(tau=task.tau), seed=seed, max_steps=20 * task.tau),
               task.actions, goal="left")


@pytest.mark.parametrize("seed", [1, 4])    # seed 1 tries UK first, seed 4 UL
def test_the_fsn_learns_an_intention_that_reaches_left_and_replays_it(seed):
    task = Hoap3Task(Brain.from_run(MODEL), "left", seed=seed)
    fsn = fsn_for(task, seed)
    first = fsn.run(task)
    assert first.reached and len(first.learned) == 1 and len(fsn.learned) == 1
    (problem, action, goal), = first.learned
    assert (problem, goal) == ("home", "left") and action in ("RL", "UL")
    tried = [a for a, _, _ in task.attempts]
    assert tried[-1] == action and set(tried[:-1]) <= {"RK", "UK"}   # the rest discarded
    assert first.discarded == len(tried) - 1
    again = fsn.run(task, learn=False)
    assert again.reached and again.used == [("home", action, "left")] and not again.failures


def test_the_knock_breaks_a_lifting_intention_and_spares_the_pushing_one():
    """The perturbation is defined by the block's height, not by the intention: it hits UL
    (U lifts the block ~4.8 cm) in every seeded attempt and never RL."""
    task = Hoap3Task(Brain.from_run(MODEL), "left", seed=2, knock=KnockConfig())
    for action in ("UL", "RL"):
        for _ in range(3):
            task.begin(action)
            state = task.state
            while task._left > 0:
                state = task.step(action)
            assert state == ("home" if action == "UL" else "left"), task.attempts
    assert task.knocks == 3


@pytest.mark.parametrize("seed", [1, 4])
def test_a_knocked_intention_times_out_an_alternative_is_learned_and_both_are_reused(seed):
    task = Hoap3Task(Brain.from_run(MODEL), "left", seed=seed)
    fsn = fsn_for(task, seed)
    assert fsn.run(task).learned == [("home", "UL", "left")]
    task.knock = KnockConfig()
    knocked = fsn.run(task)
    assert knocked.reached and knocked.failures == [("home", "UL", "left")]
    assert knocked.learned == [("home", "RL", "left")]
    assert [(f.problem, f.action, f.goal) for f in fsn.learned] == \
        [("home", "UL", "left"), ("home", "RL", "left")]           # the old FS is kept
    task.knock = None
    restored = fsn.run(task, learn=False)                           # the old one, reused
    assert restored.reached and restored.used == [("home", "UL", "left")]
    assert not restored.failures
    task.knock = KnockConfig()
    again = fsn.run(task, learn=False)                              # and the alternative
    assert again.reached and again.failures == [("home", "UL", "left")]
    assert again.used == [("home", "RL", "left")] and not again.learned


def test_the_command_writes_its_summary_picture_and_tensorboard(tmp_path):
    out = tmp_path / "fsn"
    r = subprocess.run([sys.executable, "-m", "selector.fsn_app", "--checkpoint", str(MODEL),
                        "--out", str(out)], capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 0, r.stderr
    s = json.loads((out / "summary.json").read_text())
    assert s["all_reached"] and [e["name"] for e in s["episodes"]] == \
        ["learn", "knocked", "restored", "knocked_again"]
    assert s["kept"] == [["home", "UL", "left"], ["home", "RL", "left"]]
    assert s["episodes"][1]["timed_out"] == [["home", "UL", "left"]]
    assert (out / "fsn_hoap3.png").stat().st_size > 0
    assert list((out / "tb").glob("events.out.tfevents.*"))


def test_bad_input_is_one_clear_error(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("goal: left\nfs: {beta: -1}\nknock: {above_cm: 0}\nepisodes: []\nwho: 1\n")
    r = subprocess.run([sys.executable, "-m", "selector.fsn_app", "--checkpoint", str(MODEL),
                        "--config", str(bad), "--out", str(tmp_path / "o")],
                       capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1
    for s in ("who", "fs.beta", "knock.above_cm", "episodes"):
        assert s in r.stderr, (s, r.stderr)
    r = subprocess.run([sys.executable, "-m", "selector.fsn_app", "--checkpoint",
                        str(tmp_path / "none")], capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 2 and "--checkpoint" in r.stderr
    assert not (tmp_path / "o").exists()
