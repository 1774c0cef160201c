"""The joint-action architecture in its scenarios (Erlhagen 2014 Sec 5-6 and Silva 2016 Sec 5): each
reproduces the papers' decisions; errors are caught as Silva 2016 says; emotion sets the task time;
memory and the error checks are what make the difference; bad scenarios fail clearly."""

import json
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from dnf import Architecture, ArchitectureConfig, FieldConfig, load
from joint.partner import StepConfig
from joint.scenario import ARCHITECTURE, ScenarioConfig, load_scenario, merged, run
from joint.world import PLAN, World, WorldConfig

ROOT = Path(__file__).resolve().parent.parent
SCENARIOS = sorted((ROOT / "conf" / "scenario").glob("*.yaml"))
ARCH = load(ARCHITECTURE)


def scenario(name):
    return load_scenario(ROOT / "conf" / "scenario" / f"{name}.yaml")


def decisions(tl):
    return merged([d["action"] for d in tl["decisions"]])


@pytest.fixture(scope="module")
def runs():
    return {p.stem: run(load_scenario(p), record=False)[0] for p in SCENARIOS}


@pytest.mark.parametrize("name", [p.stem for p in SCENARIOS])
def test_scenario_reproduces_the_papers_decisions(runs, name):
    tl = runs[name]
    exp = scenario(name).expect
    assert exp.decisions, "every scenario states the paper's decision sequence"
    assert decisions(tl) == exp.decisions
    assert tl["reproduced"] and all(tl["reproduced"].values()), tl["reproduced"]
    assert all(d["speech"] for d in tl["decisions"])


def test_anticipation_decides_before_the_partner_has_acted(runs):
    tl = runs["s51_anticipation"]      # Erlhagen 2014 Sec 5.1: the nut is chosen at the grasp
    first = tl["decisions"][0]
    assert first["action"] == "give_nut" and first["t"] < 4.5   # the grip lasts 0.5-4.5 s
    give2 = [d for d in tl["decisions"] if d["action"] == "give_nut"][1]
    wheel_h = next(a["t"] for a in tl["achieved"] if a["subgoal"] == "wheel_H")
    assert give2["t"] < wheel_h        # decided before his wheel is on


def test_error_caught_after_insertion_when_happy_at_the_grasp_when_afraid(runs):
    happy, fear = runs["exp2_1"], runs["exp2_2"]
    col3 = next(a["t"] for a in happy["achieved"] if a["subgoal"] == "col3")
    assert [e["kind"] for e in happy["errors"]] == ["execution"]
    assert happy["errors"][0]["t"] > col3                 # 2-1: only once it is in
    grip = next(e["t"] for e in fear["partner"] if e.get("part") == "col3")
    assert [e["kind"] for e in fear["errors"]] == ["intention"]
    assert grip < fear["errors"][0]["t"] < grip + 4.0     # 2-2: at the grasp (before the
    first_col3 = [a for a in fear["achieved"] if a["subgoal"] == "col3"][0]   # 4 s insertion)
    assert first_col3["t"] > fear["errors"][0]["t"] + 10  # the wrong insertion never happened


def test_persisting_error_makes_the_robot_angry_then_neutral(runs):
    tl = runs["exp3"]
    faces = [e for e in tl["expressions"] if e["expression"]]
    angry = next(e["t"] for e in faces if e["expression"] == "anger")
    exec_err = next(e["t"] for e in tl["errors"] if e["kind"] == "execution")
    removed = next(a["t"] for a in tl["achieved"] if a.get("undone"))
    assert exec_err + 10 < angry < removed      # only after the error has persisted
    assert faces[-1]["expression"] == "neutral"
    point = next(d for d in tl["decisions"] if d["action"] == "point_col1")
    assert point["emotion"] == "surprise"


def test_task_time_orders_fear_neutral_happy(runs):
    t = {k: runs[f"exp4_{k}"]["task_time_s"] for k in ("fear", "neutral", "happy")}
    assert t["fear"] > t["neutral"] > t["happy"], t   # paper: 2:55 > 2:30 > 1:50


def test_whole_construction_completes_in_a_valid_order(runs):
    tl = runs["exp5"]
    assert tl["complete"] and not tl["order_violations"]
    done = {a["subgoal"] for a in tl["achieved"]}
    assert done == {"wheel_R", "wheel_H", "nut_R", "nut_H", "col1", "col2", "col3", "col4",
                    "top"}
    order = [a["subgoal"] for a in tl["achieved"]]
    for s, pre in PLAN.items():
        assert all(p == "base" or order.index(p) < order.index(s) for p in pre), (s, order)
    emos = merged([e["emotion"] for e in tl["emotions"] if e["emotion"]])
    assert emos == ["fear", "neutral", "happiness"]
    fear_give = tl["done"][0]["t"] - tl["decisions"][0]["t"]      # the robot's tempo follows
    late = [d for d in tl["decisions"] if d["action"] == "receive_col1"][0]   # the emotion
    late_done = next(d["t"] for d in tl["done"] if d["action"] == "receive_col1")
    assert fear_give > 1.3 * (late_done - late["t"])


def test_a_happy_partner_switches_the_intention_check_off():
    cfg = scenario("nut_conflict")
    cfg.world.face = ["AU12"]                  # happy: the conflict is not detected
    tl, _ = run(cfg, record=False)
    assert decisions(tl)[0] == "receive_nut" and not tl["errors"]


def test_occluded_reach_needs_the_object_memory():
    knocked = load(ARCHITECTURE)
    f = knocked.field("OML_partner")
    f.kernel = replace(f.kernel, A=0.0, A_inh=0.0)      # no lateral interaction: no memory
    tl, _ = run(scenario("s52_occlusion"), arch_cfg=knocked, record=False)
    assert "give_nut" not in decisions(tl)[:1]
    visible = scenario("s52_occlusion")
    visible.partner = [s for s in visible.partner if s.do != "occlude"]
    tl, _ = run(visible, arch_cfg=knocked, record=False)
    assert decisions(tl)[0] == "give_nut"                # seen, it needs no memory


def one(tmpl, n_pops=3):
    base = next(f for f in ARCH.fields if f.name == {"decision": "IL", "several": "CSGL_next",
                                                      "memory": "OML_robot"}[tmpl])
    return ArchitectureConfig(dt=1.0, fields=[FieldConfig(
        name="F", size=10 * n_pops, tau=base.tau, h=base.h, beta=base.beta, k=base.k,
        pop_sigma=base.pop_sigma, kernel=base.kernel,
        populations=[f"p{i}" for i in range(n_pops)])])


def settle(cfg, inputs, steps=150):
    a = Architecture(cfg)
    for i, (tgt, w) in enumerate(inputs):
        a.set_input(str(i), tgt, w)
    a.run(steps, record=False)
    return a


def test_templates_have_the_documented_regimes():
    # decision: weight 1 (x k) ignites from rest, 0.9 does not; a bump needs ~0.6 to stay
    assert settle(one("decision"), [("F.p0", 1.05)]).active("F") == ["p0"]
    assert settle(one("decision"), [("F.p0", 0.9)]).active("F") == []
    a = settle(one("decision"), [("F.p0", 1.2)])
    a.set_input("0", "F.p0", 0.5)
    a.run(300, record=False)
    assert a.active("F") == []          # a single 0.5 coupling cannot hold a decision
    a = settle(one("decision"), [("F.p0", 1.2), ("F.p2", 1.1)])
    assert a.active("F") == ["p0"]      # one winner
    # several: the same thresholds, but bumps coexist
    assert settle(one("several"), [("F.p0", 1.2), ("F.p2", 1.2)]).active("F") == ["p0", "p2"]
    # memory: bumps outlive their input, several at once, and an erasing input removes one
    a = settle(one("memory"), [("F.p0", 1.3), ("F.p1", 1.3), ("F.p2", 1.3)])
    for i in range(3):
        a.set_input(str(i), None)
    a.run(400, record=False)
    assert a.active("F") == ["p0", "p1", "p2"]
    a.set_input("x", "F.p1", -1.5)
    a.run(100, record=False)
    a.set_input("x", None)
    a.run(300, record=False)
    assert a.active("F") == ["p0", "p2"]


def test_best_matching_facial_action_set_names_the_emotion():
    # Silva 2016 Fig 5: 1+2 surprise; 1+2+26 still surprise (another set); 1+2+12 happiness
    for aus, combo, emo in ((["AU1", "AU2"], "s1_2", "surprise"),
                            (["AU1", "AU2", "AU26"], "s1_2_26", "surprise"),
                            (["AU1", "AU2", "AU12"], "s1_2_12", "happiness"),
                            ([], "face", "neutral"), (["AU4", "AU7"], "s4_7", "anger")):
        a = Architecture(ARCH)
        a.set_input("face", "AOL_face.face_detected", 1.3)
        for au in aus:
            fld = next(f.name for f in ARCH.fields if f.name.startswith("AOL_")
                       and au in f.populations)
            a.set_input(au, f"{fld}.{au}", 1.3)
        a.run(120, record=False)
        assert a.winner("ASFA") == combo and a.winner("ESL") == emo, (aus, a.winner("ASFA"))


def test_bad_scenario_gets_one_error_naming_each_problem(tmp_path):
    cfg = ScenarioConfig(name="bad", world=WorldConfig(robot={"spoon": 1}), partner=[
        StepConfig(do="juggle"), StepConfig(do="insert", part="nut", after="done:dance"),
        StepConfig(do="face", aus=["AU99"])], figures=["NOPE"])
    with pytest.raises(ValueError) as e:
        run(cfg, record=False)
    msg = str(e.value)
    for bit in ("spoon", "juggle", "dance", "AU99", "NOPE"):
        assert bit in msg
    p = tmp_path / "typo.yaml"
    p.write_text("name: typo\nwrold: {}\n")
    with pytest.raises(ValueError, match="wrold"):
        load_scenario(p)


def test_world_order_check_and_partner_interrupt():
    w = World(WorldConfig(partner={"col3": 1}, achieved=["base", "wheel_R", "wheel_H",
                                                          "nut_R", "nut_H"]))
    assert w.partner_attaches("col3", 1.0) and w.order_violations() == ["col3"]
    assert w.partner_removes("col3", 2.0) and w.order_violations() == []
    assert w.seen("partner", "col3")


def test_joint_py_writes_timeline_summary_and_figures(tmp_path):
    out = tmp_path / "run"
    r = subprocess.run([sys.executable, str(ROOT / "joint.py"), "scenario=nut_conflict",
                        f"hydra.run.dir={out}"], capture_output=True, text=True, cwd=ROOT,
                       timeout=300)
    assert r.returncode == 0, r.stderr
    assert "point_nut" in r.stdout and "reproduced" in r.stdout
    assert "point_nut" in (out / "joint.log").read_text()     # the printed lines, timed
    tl = json.loads((out / "timeline.json").read_text())
    assert tl["scenario"] == "nut_conflict"
    assert tl["decisions"][0]["action"] == "point_nut" and "t" in tl["decisions"][0]
    s = json.loads((out / "summary.json").read_text())
    assert s["all_reproduced"] is True
    assert (out / "nut_conflict_fields.png").stat().st_size > 10_000
    assert list((out / "tb").glob("events.out.tfevents.*"))
    r = subprocess.run([sys.executable, str(ROOT / "joint.py"), "scenario=nope"],
                       capture_output=True, text=True, cwd=ROOT, timeout=120)
    assert r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1
    assert "unknown scenario 'nope'" in r.stderr and "exp3" in r.stderr
    r = subprocess.run([sys.executable, str(ROOT / "joint.py"), "architecture=nope.yaml",
                        f"hydra.run.dir={tmp_path / 'bad'}"], capture_output=True, text=True,
                       cwd=ROOT, timeout=120)
    assert r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1
    assert "nope.yaml" in r.stderr


def test_same_seed_same_timeline():
    a, _ = run(scenario("exp1_2"), record=False)
    b, _ = run(scenario("exp1_2"), record=False)
    strip = lambda t: {k: v for k, v in t.items() if k != "wall_s"}   # noqa: E731
    assert strip(a) == strip(b)
    assert np.isfinite([d["t"] for d in a["decisions"]]).all()


@pytest.mark.slow
def test_decisions_survive_field_noise():
    # seeded white noise (std 0.05) on every field: the same decisions in every scenario
    noisy = load(ARCHITECTURE)
    for f in noisy.fields:
        f.noise = 0.05
    for p in SCENARIOS:
        tl, _ = run(load_scenario(p), arch_cfg=noisy, seed=1, record=False)
        assert all(tl["reproduced"].values()), (p.stem, tl["reproduced"])


def test_partner_holding_out_his_hand_gets_the_piece_he_needs():
    # Erlhagen 2014 Table 1 A2: the partner asks (holds out his hand); his next sub-goal: his wheel
    cfg = ScenarioConfig(name="ask", world=WorldConfig(robot={"wheel": 1, "nut": 1},
                                                       achieved=["base", "wheel_R"]),
                         partner=[StepConfig(do="hold_out_hand", at=0.5),
                                  StepConfig(do="insert", part="wheel", after="done:give_wheel",
                                             delay=0.5)], end_s=20)
    tl, _ = run(cfg, record=False)
    assert decisions(tl)[0] == "give_wheel"
    assert [a["subgoal"] for a in tl["achieved"]] == ["wheel_H"]


def test_partner_script_shows_hand_actions_and_interrupts():
    from joint.partner import Partner

    class NoRobot:
        decisions, done, expression = [], [], None

    w = World(WorldConfig(partner={"wheel": 1}))
    p = Partner([StepConfig(do="reach", part="wheel", at=0.0, duration=1.0),
                 StepConfig(do="insert", part="wheel", duration=4.0),
                 StepConfig(do="place_back", part="wheel", at=2.0, interrupt=True)], w)
    seen = {}
    for k in range(120):
        t = k * 0.05
        p.step(t, NoRobot())
        seen.setdefault(p.hand_population(t), t)
    assert seen["reach"] == 0.0 and 1.0 <= seen["above_wheel"] < 1.1
    assert 2.0 <= seen["place_back"] < 2.1               # the insertion is interrupted
    assert "wheel_H" not in w.achieved and w.partner["wheel"] == 1
