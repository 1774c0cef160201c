"""Practice after imitation (mtrnn.practice): the robot's successful runs become its own
sequences, recorded without the sensor noise, the newest kept per placement, and the
imitation's run trains on them and says so in its summary, checkpoint and folder."""

import shutil
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
import torch

from apps.train import DataConfig, EvalConfig, TrainApp, resume_problems, run, validate
from mtrnn.brain import Brain
from mtrnn.checkpoint import load as load_ckpt
from mtrnn.data import make_batch
from mtrnn.execute import execute
from mtrnn.practice import PracticeConfig, clear, keep_newest, practise, practise_round, transfer
from mtrnn.trainer import LoopConfig, OptimConfig
from robots.demos import Demo, load_npz
from robots.env import EnvConfig, Hoap3Env
from robots.outcome import Outcome, clearance, peak_step

ROOT = Path(__file__).resolve().parent.parent
REGRESSION = ROOT / "tests" / "data" / "regression"


def test_a_run_records_its_readings_without_the_sensor_noise(brain):
    """What practice keeps of a run is the joint readings without the sensor noise (as the
    teacher's recordings are); the network acted on the noisy ones."""
    noise = 0.005
    env = Hoap3Env(EnvConfig(obs_noise=noise, act_noise=noise, seed=3))
    run_ = execute(brain, brain.is_of("UL"), env, 0.0, steps=40, seed=3)
    for noisy, clean in ((run_.P, run_.P_clean), (run_.Vd, run_.Vd_clean)):
        inside = (clean > 0.02) & (clean < 0.98)          # where the clip leaves the noise
        err = (noisy - clean)[inside]
        assert 0.6 * noise < err.std() < 1.4 * noise
        assert abs(err.mean()) < 0.3 * noise
    quiet = execute(brain, brain.is_of("UL"), Hoap3Env(), 0.0, steps=40, seed=3)
    np.testing.assert_array_equal(quiet.P, quiet.P_clean)
    np.testing.assert_array_equal(quiet.Vd, quiet.Vd_clean)


def _demo(action, off, name):
    return Demo(file=name, action=action, mode="self", offset_cm=off, view_deg=0.0,
                outcome_ok=True, arrays={"P": np.zeros((2, 8))})


def test_the_newest_runs_are_kept_per_action_and_placement():
    kept = keep_newest([], [_demo("RL", 0.25, "a"), _demo("RL", 0.25, "b"),
                            _demo("RL", -0.25, "c")], keep=2)
    kept = keep_newest(kept, [_demo("RL", 0.25, "d"), _demo("UL", 0.25, "e")], keep=2)
    assert [d.file for d in kept] == ["b", "c", "d", "e"]     # "a" dropped for "d"


def test_practice_rounds_train_on_the_successful_runs(brain):
    """Each round's successes (outcome = the action) are self-mode sequences of that action at
    their placement; the training gets the kept ones after every round."""
    got = []
    cfg = PracticeConfig(rounds=2, offsets=[-0.25, 0.25], trials=1, keep=1, epochs=1)
    kept, report = practise(brain, ["UL"], cfg, lambda k, e: got.append(list(k)),
                            log=lambda *_: None)
    assert [r["runs"]["UL"] for r in report] == [2, 2]
    assert all(r["succeeded"]["UL"] >= 1 for r in report)     # the shipped UL at +-0.25 cm
    assert len(got) == 2 and got[-1] == kept
    assert len(kept) == report[-1]["succeeded"]["UL"]          # keep=1: round 2's replace
    for d in kept:
        assert (d.action, d.mode) == ("UL", "self") and d.file.startswith("UL_round1_")
        assert d.arrays["P"].shape == (brain.lengths["UL"], 8)
        assert d.arrays["Vv"].shape == (brain.lengths["UL"], 192)
        assert d.arrays["block"][-1, 1] >= 0.05                # left, where UL puts it


def test_practice_settings_are_checked():
    bad = PracticeConfig(rounds=-1, trials=0, seed=0, offsets=[9.0])
    problems = bad.validate()
    for needle in ("practice.rounds must be in 0..100", "practice.trials must be >= 1",
                   "practice.seed must be >= 1 (seed 0 is the evaluation's",
                   "practice.offsets"):
        assert any(needle in p for p in problems), (needle, problems)
    cfg = TrainApp(data=DataConfig(root=str(ROOT / "data/demos")),
                   practice=PracticeConfig(rounds=1))
    assert any("data.observe_only), and there are none" in p for p in validate(cfg))


def test_an_imitation_run_with_practice_keeps_its_runs(tmp_path):
    """A run with practice writes the kept runs into <run>/practice/, its summary says what
    each round did, and its checkpoint is the practised model, which resume refuses."""
    start = tmp_path / "first"
    shutil.copytree(REGRESSION, start)
    cfg = TrainApp(
        init_from=str(start),
        # UL learned "by watching" here: its own sequences are left out, and it is practised
        data=DataConfig(root=str(ROOT / "data/demos"), observe_only=["UL"]),
        loop=LoopConfig(epochs=2, checkpoint_every=2, log_every=1),
        optim=OptimConfig(lr=0.0005),
        eval=EvalConfig(is_map_n=3, execute=False, recognize=False),
        practice=PracticeConfig(rounds=1, offsets=[0.25], trials=2, epochs=2))
    summary = run(cfg, tmp_path / "run", log=lambda *_: None)
    rounds = summary["practice"]["rounds"]
    assert len(rounds) == 1 and rounds[0]["runs"] == {"UL": 2}
    kept = summary["practice"]["kept"]
    assert len(kept) == rounds[0]["succeeded"]["UL"] >= 1
    assert rounds[0]["kept_clearance_cm"]["UL"] >= 0     # kept runs passed the check
    for name in kept:
        arrays = load_npz(tmp_path / "run" / "practice" / name)
        assert arrays["P"].shape[1] == 8 and np.isfinite(arrays["P"]).all()
    _, meta = load_ckpt(tmp_path / "run" / "checkpoint")
    assert meta["practice"] == {"rounds": 1, "kept": kept}
    brain_ = Brain.load(tmp_path / "run" / "checkpoint")[0]
    assert any("practised after its training" in p
               for p in resume_problems(meta, cfg, brain_, []))


def test_a_kept_run_is_replayed_where_no_run_has_succeeded_yet(brain):
    """`transfer` replays a kept run's arm course only at the placements that have no kept run
    and lie within `transfer_cm` of it; what it records is a run of its own there (the block
    starts at the new placement), kept as the action's where its outcome is the action."""
    cfg = PracticeConfig(offsets=[0.25], trials=1)
    kept = [x["demo"] for x in practise_round(brain, ["UL"], cfg, 0) if x["demo"]]
    assert len(kept) == 1                                      # the shipped UL at +0.25 cm
    cfg = PracticeConfig(offsets=[-0.75, 0.25, 0.75, 2.25], trials=2, transfer_cm=0.5)
    out = transfer(kept, ["UL"], cfg, 0)
    assert [(x["offset_cm"], x["from_cm"]) for x in out] == [(0.75, 0.25)]
    src, x = kept[0], out[0]
    assert x["label"] == "UL"                                  # the course works 0.5 cm away
    d = x["demo"]
    assert (d.action, d.mode, d.offset_cm) == ("UL", "self", 0.75)
    assert d.file == "UL_round0_+0.75cm_from+0.25cm_2.npz"
    np.testing.assert_allclose(d.arrays["block"][0, 1] - src.arrays["block"][0, 1], 0.005,
                               atol=1e-4)
    np.testing.assert_allclose(d.arrays["P"], src.arrays["P"], atol=0.05)   # the same course
    assert not np.array_equal(d.arrays["P"], src.arrays["P"])               # ... run anew
    assert transfer(kept, ["UL"], PracticeConfig(offsets=[0.75], transfer_cm=0.25), 0) == []


def test_kept_runs_can_be_taught_from_their_first_primitives_peak(brain):
    """With `whole_runs` off a kept run's loss counts only from the step its first primitive
    peaked on (U: the block at its highest), so the practice teaches what comes after it and
    not the first half again; on, the whole run as before. The run is the same either way."""
    cfg = PracticeConfig(offsets=[0.25], trials=1, whole_runs=False)
    d = next(x["demo"] for x in practise_round(brain, ["UL"], cfg, 0) if x["demo"])
    z = d.arrays["block"][:, 2]
    assert d.loss_from == int(np.argmax(z)) and 10 < d.loss_from < d.steps - 10
    assert z[d.loss_from] - z[0] > 0.03                         # U's lift, as judged
    mask = make_batch([d], brain.maps, brain.actions).mask[0]
    assert not mask[:d.loss_from].any() and bool(mask[d.loss_from:d.steps].all())
    whole = next(x["demo"] for x in practise_round(brain, ["UL"], replace(cfg, whole_runs=True),
                                                   0) if x["demo"])
    assert whole.loss_from == 1
    np.testing.assert_array_equal(whole.arrays["P"], d.arrays["P"])
    with pytest.raises(ValueError, match="R or U"):
        peak_step(d.arrays["block"], "K")


def test_a_round_that_distorts_the_is_map_is_undone(brain):
    """With `max_x`, a round whose training leaves more of the IS map distorted than that is
    undone: the next round starts from the model's parameters and the kept runs as they were
    before it, and so does whoever gets the model after the last."""
    brain = Brain.load(REGRESSION / "checkpoint")[0]                 # this test's own copy
    before = {k: v.clone() for k, v in brain.model.state_dict().items()}

    asked = []

    def scramble(kept, epochs):          # a training that wrecks the slow context's dynamics
        asked.append(epochs)
        with torch.no_grad():
            brain.model.W_cc.mul_(-3.0)

    cfg = PracticeConfig(rounds=2, offsets=[0.25], trials=1, max_x=0.05)
    kept, report = practise(brain, ["UL"], cfg, scramble, log=lambda *_: None, map_n=5)
    assert len(report) == 2 and kept == []
    for rep in report:              # round 2 acts from the restored model: UL works again
        assert rep["undone"] and rep["is_map_x"] > 0.05 and rep["succeeded"]["UL"] == 1
    assert asked == [250, 125, 62] * 2      # each tried gentler, down to min_epochs (60)
    for k, v in brain.model.state_dict().items():
        torch.testing.assert_close(v, before[k], rtol=0, atol=0)


def test_a_round_over_the_map_bound_is_kept_where_fewer_epochs_stay_within_it(brain):
    """A round whose training distorts the map over `max_x` is trained again from before it
    with half the epochs, and half again down to `min_epochs`; the first that stays within the
    bound is kept, and the report says with how many epochs."""
    brain = Brain.load(REGRESSION / "checkpoint")[0]
    before = {k: v.clone() for k, v in brain.model.state_dict().items()}
    asked = []

    def harsh_when_long(kept, epochs):   # long trainings wreck the map, short ones nudge it
        asked.append(epochs)
        with torch.no_grad():
            brain.model.W_cc.mul_(-3.0 if epochs > 100 else 1.001)

    cfg = PracticeConfig(rounds=1, offsets=[0.25], trials=1, max_x=0.05, min_epochs=60)
    kept, report = practise(brain, ["UL"], cfg, harsh_when_long, log=lambda *_: None, map_n=5)
    assert asked == [250, 125, 62]
    assert report[0]["epochs"] == 62 and not report[0]["undone"] and len(kept) == 1
    torch.testing.assert_close(brain.model.W_cc, before["W_cc"] * 1.001)   # from before it
    asked.clear()
    brain.model.load_state_dict(before)
    cfg = PracticeConfig(rounds=1, offsets=[0.25], trials=1, max_x=0.05, min_epochs=250)
    _, report = practise(brain, ["UL"], cfg, harsh_when_long, log=lambda *_: None, map_n=5)
    assert asked == [250] and report[0]["undone"]            # min_epochs = epochs: no retry


def test_a_success_is_kept_only_with_a_margin_over_the_worlds_check():
    """`clear`: each half passed the check by the margin (R's carry over 1.5 cm, U's lift over
    3 cm, L's final place over y = 5 cm); K has none; margin 0 takes every success."""
    def rl(carry_cm, y_cm):
        return Outcome("RL", "R", "L", carry_cm / 100, 0.0, 0.0, y_cm / 100)

    assert clear(rl(1.81, 5.31), 0.3)
    assert not clear(rl(1.79, 6.5), 0.3)          # R only just: its carry would be taught
    assert not clear(rl(2.5, 5.29), 0.3)          # L only just
    assert clear(rl(1.51, 5.01), 0.0)
    assert clear(Outcome("UK", "U", "K", 0.0, 0.0331, 80.0, 0.0), 0.3)
    assert not clear(Outcome("UK", "U", "K", 0.0, 0.0329, 80.0, 0.0), 0.3)
    assert clearance(rl(1.81, 5.31)) == pytest.approx(0.0031)   # the worse half, L
    assert clearance(Outcome("UK", "U", "K", 0.0, 0.0331, 80.0, 0.0)) == pytest.approx(0.0031)
    assert clearance(Outcome("R?", "R", "?", 0.03, 0.0, 0.0, 0.0)) == -np.inf
