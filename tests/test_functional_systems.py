"""NARLE's functional systems (Sandamirskaya et al., Fig 1, Eq 3-4) and the network that learns
sequences with them (Fig 6): the FS unit's timing, and on a seeded chain of states the FSN
learns one FS per transition, backwards from the goal, from exploration or one demonstration,
and relearns around a broken transition while keeping the old FS for when it works again."""

import numpy as np
import pytest

from dnf.fsn import FSN, FSNConfig
from dnf.functional_system import FSConfig, FunctionalSystem


def run_unit(problem_steps, goal_steps, steps=80, tau=20):
    fs = FunctionalSystem(FSConfig(tau=tau), problem="p", action="a")
    on = []
    for t in range(steps):
        fs.step(match=float(t in problem_steps), goal=float(t in goal_steps))
        on.append(fs.on)
    return fs, np.array(on)


def test_the_action_is_on_one_step_after_the_problem_held_and_off_one_step_after_the_goal():
    fs, on = run_unit(problem_steps=range(5, 8), goal_steps=range(15, 80))
    assert not on[:6].any() and on[6]                 # problem at step 5 -> action at 6
    assert on[6:16].all()                            # held after the problem is gone (step 8)
    assert not on[16:].any()                         # goal at 15 -> off at 16
    assert fs.done and not fs.failed


def test_without_the_goal_the_action_stops_after_tau_and_flags_a_failure():
    for tau in (10, 20, 33):
        fs, on = run_unit(problem_steps=range(5, 8), goal_steps=(), steps=120, tau=tau)
        t_on = int(np.argmax(on))
        t_off = t_on + int(np.argmin(on[t_on:]))
        assert abs(t_off - (t_on + tau)) <= 1
        assert fs.failed and not fs.done


class Chain:
    """States 0..n, the goal n; at state i the seeded action right[i] completes after
    `duration` steps and leads to i + 1, any other action does nothing (it never completes)."""

    def __init__(self, n=5, actions=("A", "B", "C", "D"), duration=4, seed=3):
        rng = np.random.default_rng(seed)
        self.n, self.actions, self.duration = n, list(actions), duration
        self.right = {i: {self.actions[int(rng.integers(len(actions)))]: i + 1}
                      for i in range(n)}
        self.reset()

    def reset(self):
        self.state, self.progress = 0, 0
        return self.state

    def step(self, action):
        to = self.right.get(self.state, {}).get(action)
        if to is None:
            return self.state
        self.progress += 1
        if self.progress >= self.duration:
            self.state, self.progress = to, 0
        return self.state


def trained(chain, episodes=None):
    fsn = FSN(FSNConfig(seed=1), chain.actions, goal=chain.n)
    eps = [fsn.run(chain) for _ in range(episodes or chain.n)]
    return fsn, eps


def test_exploration_learns_exactly_n_fss_backwards_from_the_goal_and_replays_them():
    chain = Chain(n=5)
    fsn, eps = trained(chain, episodes=8)
    assert all(e.reached for e in eps)
    assert [fs.problem for fs in fsn.learned] == [4, 3, 2, 1, 0]         # backwards
    assert [len(e.learned) for e in eps] == [1, 1, 1, 1, 1, 0, 0, 0]     # one per episode
    assert all(fs.action in chain.right[fs.problem] for fs in fsn.learned)
    replay = fsn.run(chain, learn=False)
    assert replay.reached and [u[0] for u in replay.used] == [0, 1, 2, 3, 4]
    assert replay.discarded == 0 and not replay.learned


def test_one_demonstration_segmented_by_cos_events_suffices():
    chain = Chain(n=4, seed=8)
    states, actions, cos = [chain.reset()], [None], [False]
    for i in range(chain.n):
        a = next(iter(chain.right[i]))
        for _ in range(chain.duration):
            before = chain.state
            states.append(chain.step(a))
            actions.append(a)
            cos.append(chain.state != before)
    fsn = FSN(FSNConfig(), chain.actions, goal=chain.n)
    kept = fsn.learn_from_demonstration(states, actions, cos)
    assert [k[0] for k in kept] == [3, 2, 1, 0]
    replay = fsn.run(chain, learn=False)
    assert replay.reached and len(replay.used) == chain.n


def test_a_broken_transition_gives_one_alternative_and_the_old_fs_is_kept_and_reused():
    chain = Chain(n=5, seed=3)
    fsn, _ = trained(chain)
    old = {fs.problem: fs.action for fs in fsn.learned}
    k = 2
    broken = old[k]
    alternative = next(a for a in chain.actions if a != broken)
    chain.right[k] = {alternative: k + 1}                    # the learned action fails now
    ep = fsn.run(chain)
    assert ep.reached
    assert ep.failures == [(k, broken, k + 1)]                # the prediction failed once
    assert ep.learned == [(k, alternative, k + 1)]            # one alternative FS
    assert len(fsn.learned) == chain.n + 1                    # the old one is kept
    chain.right[k] = {broken: k + 1}                          # restored; the detour closed
    ep = fsn.run(chain)
    assert ep.reached and not ep.learned and not ep.failures
    assert (k, broken, k + 1) in ep.used                      # the old FS, reused


def test_bad_fs_settings_are_named():
    with pytest.raises(ValueError, match=r"fsn.fs.tau must be an integer >= 1, got 0; "
                                         r"fsn.fs.sigma must be >= 0, got -1"):
        FSN(FSNConfig(fs=FSConfig(tau=0, sigma=-1.0)), ["A"], goal=1)
