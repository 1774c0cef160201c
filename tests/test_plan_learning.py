"""The toy vehicle's assembly plan learned with NARLE's Eq 2 from one demonstrated construction
(`joint/learn_plan.py`, `conf/dnf/plan_learning.yaml`) and swapped into the joint-action
architecture (`joint/plan.py`)."""

import collections
import json
import subprocess
import sys
from pathlib import Path

import pytest

from dnf.config import load
from joint import learn_plan
from joint.plan import FIXED, PlanError, of, save, with_plan
from joint.plan import load as load_plan
from joint.scenario import ARCHITECTURE, ROOT, load_scenario, run

ARCH = load(ARCHITECTURE)


def as_sets(plan):
    return {s: set(p) for s, p in plan.items()}


@pytest.fixture(scope="module")
def exp5_learned():
    events = learn_plan.demonstration("exp5")
    arch, _ = learn_plan.learn(events, record=False)
    return events, arch


def test_the_shipped_architecture_is_wired_by_the_fixed_plan_and_with_plan_rebuilds_it():
    assert of(ARCH) == FIXED
    key = lambda c: (c.source, c.target, round(c.weight, 9))    # noqa: E731
    assert collections.Counter(map(key, with_plan(ARCH, FIXED).connections)) == \
        collections.Counter(map(key, ARCH.connections))


def test_the_plan_learned_from_exp5s_construction_is_the_shipped_plan(exp5_learned):
    """One demonstration (Silva 2016 Exp 5's whole construction, the partner's side first):
    the thresholded weights are exactly the fixed plan; paired weights near 1, the rest ~0."""
    events, arch = exp5_learned
    assert [s for _, s in events][:3] == ["wheel_H", "nut_H", "wheel_R"]
    assert as_sets(learn_plan.readout(arch)) == as_sets(FIXED)
    pw = learn_plan.pair_weights(arch)
    big = sorted(float(w) for side in pw.values() for w in side.ravel() if w > 0.5)
    assert len(big) == 14 and big[0] > 0.85    # one per side-pair: col1 and above on both
    small = [float(w) for side in pw.values() for w in side.ravel() if w <= 0.5]
    assert max(small) < 0.01


def test_a_demonstration_in_another_valid_order_learns_the_same_plan():
    events = [(2.0, "wheel_R"), (6.0, "nut_R"), (10.0, "wheel_H"), (14.0, "nut_H"),
              (18.0, "col1"), (22.0, "col2"), (26.0, "col3"), (30.0, "col4"), (34.0, "top")]
    arch, _ = learn_plan.learn(events, record=False)
    assert as_sets(learn_plan.readout(arch)) == as_sets(FIXED)


def test_a_demonstration_of_another_column_order_learns_that_order():
    """The plan is learned, not read back: columns shown 1, 3, 2, 4 give col3 <- col1,
    col2 <- col3, col4 <- col2."""
    events = [(2.0, "wheel_H"), (6.0, "wheel_R"), (10.0, "nut_R"), (14.0, "nut_H"),
              (18.0, "col1"), (22.0, "col3"), (26.0, "col2"), (30.0, "col4"), (34.0, "top")]
    arch, _ = learn_plan.learn(events, record=False)
    plan = learn_plan.readout(arch)
    assert plan["col3"] == ("col1",) and plan["col2"] == ("col3",) and plan["col4"] == ("col2",)
    assert plan["col1"] == ("nut_R", "nut_H") and plan["top"] == ("col4",)


def test_after_learning_the_newest_part_preshapes_what_can_come_next(exp5_learned):
    """Recall: with only NEWEST_R.wheel_R seen, ADDED_R is highest at nut_R (below
    ignition: a prediction, not an event)."""
    _, arch = exp5_learned
    arch.reset()
    arch.apply_inputs({"n": ("NEWEST_R.wheel_R", 1.3)})
    arch.run(60, record=False)
    f = arch.cfg.field("ADDED_R")
    u = arch.field_u("ADDED_R")
    best = max(f.populations, key=lambda p: u[int(f.centre(p))])
    assert best == "nut_R" and u.max() < 0


@pytest.mark.slow
def test_every_scenario_reproduces_with_the_learned_plan_swapped_in(exp5_learned, tmp_path):
    _, arch = exp5_learned
    save(learn_plan.readout(arch), tmp_path / "plan.yaml")
    plan = load_plan(tmp_path / "plan.yaml")
    for path in sorted((ROOT / "conf" / "scenario").glob("*.yaml")):
        cfg = load_scenario(path)
        tl, _ = run(cfg, record=False, plan=plan)
        assert all(tl["reproduced"].values()), (cfg.name, tl["reproduced"])


def test_a_wrong_plan_is_one_error_naming_each_problem(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("prerequisites:\n  wheel_R: [base]\n  wheel_H: [base]\n  nut_R: [wheel_R]\n"
                   "  nut_H: [wheel_H]\n  col1: [nut_R, nut_H]\n  col2: [col3]\n"
                   "  col3: [col2]\n  col4: [col3]\n  top: [col9]\n  roof: [top]\n")
    with pytest.raises(PlanError) as e:
        load_plan(bad)
    msg = str(e.value)
    assert "unknown sub-goal 'roof'" in msg and "unknown prerequisite 'col9'" in msg
    bad.write_text("prerequisites:\n  wheel_R: [base]\n  wheel_H: [base]\n  nut_R: [wheel_R]\n"
                   "  nut_H: [wheel_H]\n  col1: [nut_R, nut_H]\n  col2: [col3]\n"
                   "  col3: [col2]\n  col4: [col3]\n  top: [col4]\n")
    with pytest.raises(PlanError, match="a cycle: col2, col3, col4, top"):
        load_plan(bad)
    r = subprocess.run([sys.executable, "-m", "joint.report", "--plan", str(bad)],
                       capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 2 and "cycle" in r.stderr and len(r.stderr.strip().splitlines()) == 1


def test_the_command_writes_the_plan_weights_summary_figures_and_tensorboard(tmp_path):
    out = tmp_path / "lp"
    r = subprocess.run([sys.executable, "-m", "joint.learn_plan", "--out", str(out)],
                       capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 0, r.stderr
    assert "equals the shipped plan: yes" in r.stdout
    s = json.loads((out / "summary.json").read_text())
    assert s["equals_shipped"] and as_sets(s["plan"]) == as_sets(FIXED)
    assert as_sets(load_plan(out / "plan.yaml")) == as_sets(FIXED)
    for f in ("learned.safetensors", "learned.json", "plan_learning.png", "plan_weights.png"):
        assert (out / f).stat().st_size > 0
    assert list(Path(out / "tb").glob("events.out.tfevents.*"))
    # the saved weights load back into the learning architecture and read out the same plan
    from dnf.architecture import Architecture
    a = Architecture(load(learn_plan.ARCHITECTURE))
    a.load_learned(out / "learned")
    assert as_sets(learn_plan.readout(a)) == as_sets(FIXED)


def test_a_scenario_that_is_not_a_whole_construction_is_refused():
    r = subprocess.run([sys.executable, "-m", "joint.learn_plan", "--scenario", "exp2_1",
                        "--out", "/nonexistent/never"], capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 2 and "not a demonstration of the whole construction" in r.stderr
    r = subprocess.run([sys.executable, "-m", "joint.learn_plan", "--scenario", "nope"],
                       capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 2 and "unknown scenario 'nope'" in r.stderr
