"""The partner-aware HOAP-3 (selector/): the fields' decisions follow the joint-action logic at
the bench, made for whichever intentions the model has learned; the layering keeps dnf/ and
joint/ free of mtrnn/ and robots/; bad tasks and architectures are one clear error."""

import ast
import json
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import pytest

from dnf.config import ArchitectureError
from mtrnn.brain import Brain
from robots.outcome import tilt_deg
from selector.architecture import build
from selector.intentions import goals, intentions
from selector.loop import Bench, LoopConfig
from selector.task import load_task

ROOT = Path(__file__).resolve().parent.parent
FIRST = ROOT / "tests" / "data" / "regression"
IMITATED = ROOT / "tests" / "data" / "imitation"


@pytest.fixture(scope="module")
def brains():
    return {"first": Brain.from_run(FIRST), "imitated": Brain.from_run(IMITATED)}


def run(name, brain, **loop):
    task = load_task(ROOT / "conf" / "task" / f"{name}.yaml")
    tl, hist = Bench(task, brain, build(intentions(brain), list(goals())),
                     LoopConfig(**loop)).run()
    return task, tl, hist


@pytest.fixture(scope="module")
def runs(brains):
    out = {}
    for p in sorted((ROOT / "conf" / "task").glob("*.yaml")):
        task = load_task(p)
        out[task.name] = run(task.name, brains["first" if task.unlearned else "imitated"])
    return out


# -- layering -----------------------------------------------------------------------------------
def imports_of(pkg: str) -> set[str]:
    names = set()
    for f in (ROOT / pkg).rglob("*.py"):
        for node in ast.walk(ast.parse(f.read_text())):
            if isinstance(node, ast.Import):
                names |= {a.name.split(".")[0] for a in node.names}
            elif isinstance(node, ast.ImportFrom) and node.module and not node.level:
                names.add(node.module.split(".")[0])
    return names


def test_dnf_and_joint_import_neither_mtrnn_nor_robots():
    for pkg in ("dnf", "joint"):
        assert not imports_of(pkg) & {"mtrnn", "robots", "selector"}, pkg
    assert {"mtrnn", "dnf", "robots"} <= imports_of("selector")
    code = ("import sys, dnf.architecture, dnf.config, dnf.figures, apps.joint, joint.scenario;"
            "print(sorted({m.split('.')[0] for m in sys.modules} & {'mtrnn', 'robots'}))")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT,
                       timeout=120)
    assert r.stdout.strip() == "[]", r.stdout + r.stderr


# -- the architecture, made for the model ---------------------------------------------------------
def test_populations_are_the_models_intentions(brains):
    for brain in brains.values():
        arch = build(intentions(brain), list(goals()))
        for f in ("ASL", "IMITATE", "COMPLETE", "DONE_act"):
            assert arch.field(f).populations == brain.actions
        assert arch.field("AEL").populations == brain.actions + ["warn"]
        assert arch.field("GOAL").populations == sorted(goals())
    first = build(intentions(brains["first"]), list(goals()))
    imitated = build(intentions(brains["imitated"]), list(goals()))
    assert not any("RL" in c.source + c.target for c in first.connections)
    assert any(c.source == "GOAL.left" and c.target == "COMPLETE.RL"
               for c in imitated.connections)


def test_an_architecture_that_does_not_fit_is_one_error(brains, tmp_path):
    doc = (ROOT / "conf" / "dnf" / "selector.yaml").read_text()
    bad = tmp_path / "bad.yaml"
    bad.write_text(doc.replace("name: AEL, size: 50, populations: [$intentions, warn]",
                               "name: AEL, size: 50, populations: [RK, UK, warn]"))
    with pytest.raises(ArchitectureError, match=r"bad.yaml: does not fit the model: field "
                                                r"AEL lacks populations \['UL'\]"):
        build(intentions(brains["first"]), list(goals()), bad)
    bad.write_text(doc.replace("populations: [$first]", "populations: [$firsts]"))
    with pytest.raises(ArchitectureError, match=r"unknown list '\$firsts'"):
        build(intentions(brains["first"]), list(goals()), bad)


def test_decision_and_memory_templates_have_their_regimes():
    """Three couplings of 0.4 ignite a decision field, two do not; a memory outlives its
    input (the units conf/dnf/selector.yaml's weights are set in)."""
    import yaml

    from dnf.architecture import Architecture
    from dnf.config import from_dict

    t = yaml.safe_load((ROOT / "conf" / "dnf" / "selector.yaml").read_text())["templates"]
    for name, amp, on in (("decision", 0.8, False), ("decision", 1.2, True),
                          ("memory", 1.0, True)):
        cfg = from_dict({"fields": [{**t[name], "name": "F", "size": 40,
                                     "populations": ["a", "b", "c", "d"]}]}, "t")
        a = Architecture(cfg)
        a.set_input("x", "F.b", amp)
        a.run(120, record=False)
        assert ("b" in a.active("F")) == on, (name, amp)
        a.set_input("x", None)
        a.run(200, record=False)
        assert ("b" in a.active("F")) == (name == "memory" and on), (name, amp)


# -- the tasks' logic -----------------------------------------------------------------------------
def test_every_task_follows_the_architectures_logic(runs):
    bad = {n: tl["reproduced"] for n, (_, tl, _) in runs.items()
           if not all(tl["reproduced"].values())}
    assert not bad


@pytest.mark.parametrize("name", ["complete_left_r", "complete_left_u", "complete_knocked_r",
                                  "complete_knocked_u"])
def test_completion_picks_the_goals_intention_among_the_partners_first_primitive(
        runs, brains, name):
    task, tl, _ = runs[name]
    first = task.partner[0].does[0]
    want = [i.name for i in intentions(brains["imitated"])
            if i.first == first and task.goal in i.goals]
    turn = tl["turns"][0]
    assert [turn["enacted"]] == want
    assert tl["decisions"][0]["action"] == want[0]
    assert tl["decisions"][0]["t"] < turn["t_hand_over"]           # decided before
    assert turn["intention"]["from_step"] > 0 and turn["goal_reached"]
    assert turn["cos"]["reached"] and turn["cos"]["t"] > turn["t_hand_over"]


def test_error_in_intention_is_signalled_before_the_tip_and_lesioned_it_is_not(runs):
    _, tl, _ = runs["error_left"]
    turn = tl["turns"][0]
    assert tl["errors"][0]["goal"] == "knocked_right"
    assert tl["warnings"] and turn["stopped"] and turn["t_tipped"] is None
    assert tl["warnings"][0]["t"] < turn["t_end"] and turn["enacted"] == "UL"
    assert turn["goal_reached"]
    _, tl, hist = runs["error_left_no_monitor"]
    turn = tl["turns"][0]
    assert not tl["warnings"] and not tl["errors"] and not turn["stopped"]
    assert turn["t_tipped"] is not None and not turn["goal_reached"]
    # the tipped block's last pose decides whether the world's check calls the second half a
    # knock (`K`) or neither (`?`): a falling block's contacts differ across CPUs (seen: `?` on
    # an AMD EPYC VM, `K` elsewhere); never the partner's goal, L
    assert turn["outcome"][1] in ("K", "?")


def test_novel_action_is_flagged_nothing_is_enacted_and_the_run_says_how_to_learn_it(runs):
    _, tl, _ = runs["novelty_rl"]
    assert tl["novel"] and tl["turns"][0]["enacted"] is None
    assert not [d for d in tl["decisions"] if d["action"] != "warn"]
    assert "python train.py experiment=imitate_rl" in " ".join(tl["notes"])


def test_no_learned_action_is_flagged_novel(runs):
    for name, (task, tl, _) in runs.items():
        if not task.unlearned:
            assert not tl["novel"], name


def test_occlusion_hides_the_partner_and_the_inference_carries(runs):
    task, tl, hist = runs["occlusion_ul"]
    lo, hi = task.partner[0].occlude
    hidden = [e["t"] for e in tl["evidence"] if e["hidden"]]
    assert hidden and min(hidden) == lo and max(hidden) == hi - 1
    during = [e for e in tl["evidence"] if e["hidden"]]
    assert during[0]["nll"] == during[-1]["nll"]         # nothing is scored meanwhile
    assert (hist["classes"][lo + 1:hi] >= 2).sum() == 0   # no block on the retina
    assert tl["turns"][0]["enacted"] == "UL"


def test_taking_turns_never_repeats_what_was_done(runs):
    _, tl, _ = runs["take_turns"]
    shown = [t["recognised"] for t in tl["turns"]]
    done = [t["enacted"] for t in tl["turns"]]
    assert len(set(shown + done)) == len(shown + done) == 4


@pytest.mark.parametrize("offset", [-2.0, 0.0, 2.0])
def test_hand_at_the_side_shows_k_before_the_block_tips(offset):
    """The partner's hand at the block's side (not the robot's own green hands, which its
    kinematics tells it) is seen only in K, and at least 4 control steps before the block
    tips, over offsets and views."""
    from robots.demonstrator import Demonstrator
    from robots.env import Hoap3Env
    from selector.perception import hand_at_side

    env = Hoap3Env()
    demo = Demonstrator(env)
    for action in ("UK", "RK", "UL", "RL"):
        for view in (-15.0, 0.0, 15.0):
            env.reset(offset_cm=offset, view_deg=view, mode="other")
            demo.begin(action)
            seen, tip, t = [], None, 0
            while (o := demo.step()) is not None:
                t += 1
                if hand_at_side(o.classes, o.own) >= LoopConfig().side:
                    seen.append((t, demo.label))
                if tip is None and tilt_deg(o.block[3:]) > 45:
                    tip = t
            assert all(lab in "KLH" for _, lab in seen), (action, view, seen)
            if "K" in action:
                first = next(t for t, lab in seen if lab == "K")
                assert first <= (tip or t) - 4, (action, view, first, tip)


@pytest.mark.slow
def test_completion_and_imitation_reach_their_outcome_over_offsets_and_noise(brains):
    """Offsets -2..+2 cm x noise seeds 0-2: every completion and imitation task reaches its
    outcome in >= 90 % of the runs, but for the imitated RL, whose own execution carries the
    block too short at +1 and +2 cm now and then (13/15 here; the same runs fail in
    `python -m mtrnn.execute` on this model): there the fields still chose RL every time."""
    from apps.partner_report import sweep

    rows, _ = sweep(brains)
    share = {r["task"]: r["ok"] / r["runs"] for r in rows}
    assert set(share) >= {"complete_left_r", "complete_left_u", "complete_knocked_r",
                          "complete_knocked_u", "imitate_ul", "imitate_rl", "occlusion_ul"}
    assert all(v >= 0.9 for k, v in share.items() if k != "imitate_rl"), share
    assert share["imitate_rl"] >= 0.85, share
    rl = next(r for r in rows if r["task"] == "imitate_rl")
    assert set(rl["enacted"]) == {"RL"}                            # chosen in every run


# -- the command ---------------------------------------------------------------------------------
def test_partner_py_writes_timeline_summary_figures_and_video(tmp_path):
    r = subprocess.run([sys.executable, str(ROOT / "partner.py"), "task=complete_left_u",
                        f"checkpoint={FIRST}", "hydra.run.dir=run"], capture_output=True,
                       text=True, cwd=tmp_path, timeout=300,
                       env={**__import__("os").environ, "MUJOCO_GL": "egl"})
    assert r.returncode == 0, r.stderr
    run_dir = tmp_path / "run"
    tl = json.loads((run_dir / "timeline.json").read_text())
    s = json.loads((run_dir / "summary.json").read_text())
    assert s["all_reproduced"] and s["decision_t"] < s["hand_over_t"][0]
    assert tl["evidence"] and len(tl["evidence"][0]["posterior"]) == 3
    assert (run_dir / "complete_left_u_fields.png").exists() and (run_dir / "tb").is_dir()
    assert (run_dir / "complete_left_u.mp4").exists() or s.get("video_skipped")
    assert "decided UL" in (run_dir / "partner.log").read_text()


@pytest.mark.parametrize("args,needle", [
    (["task=imitate_rl", f"checkpoint={FIRST}"], "needs ['RL'], which the model has not learned"),
    (["task=novelty_rl", f"checkpoint={IMITATED}"], "is about ['RL'] being unlearned"),
    (["task=hand_stand"], "unknown task 'hand_stand'"),
    (["task.goal=upside_down", f"checkpoint={FIRST}"], "unknown goal 'upside_down'"),
    (["task.knockout=[XYZ]", f"checkpoint={FIRST}"], "knockout names unknown fields ['XYZ']"),
    (["loop.noise=nan", f"checkpoint={FIRST}"], "loop.noise must be a finite number"),
])
def test_bad_task_is_one_line_and_writes_nothing(tmp_path, args, needle):
    r = subprocess.run([sys.executable, str(ROOT / "partner.py"), *args, "hydra.run.dir=run"],
                       capture_output=True, text=True, cwd=tmp_path, timeout=120)
    assert r.returncode == 2 and "Traceback" not in r.stderr
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and needle in lines[0], r.stderr
    assert list(tmp_path.iterdir()) == []


def test_same_seed_same_timeline(brains):
    _, a, _ = run("error_left", brains["first"], noise=0.005, seed=3)
    _, b, _ = run("error_left", brains["first"], noise=0.005, seed=3)
    for tl in (a, b):
        tl.pop("wall_s")
        tl.pop("real_time_x")
    assert a == b


def test_a_task_file_with_a_wrong_type_is_one_error(tmp_path):
    p = tmp_path / "t.yaml"
    p.write_text("name: t\ntask: imitate\npartner: [{does: UL, view_deg: left}]\n")
    with pytest.raises(ValueError, match=r"t.yaml: task.partner\[0\].view_deg must be a finite "
                                         "number, got 'left'"):
        load_task(p)
    t = replace(load_task(ROOT / "conf" / "task" / "imitate_ul.yaml"), task="dance")
    assert "task must be one of imitate, complete, take_turns" in t.validate()[0]


def test_an_architecture_that_does_not_fit_stops_partner_py_and_writes_nothing(tmp_path):
    doc = (ROOT / "conf" / "dnf" / "selector.yaml").read_text()
    bad = tmp_path / "arch.yaml"
    bad.write_text(doc.replace("populations: [$intentions, warn]", "populations: [RK, warn]"))
    r = subprocess.run([sys.executable, str(ROOT / "partner.py"), f"architecture={bad}",
                        f"checkpoint={FIRST}"], capture_output=True, text=True, cwd=tmp_path,
                       timeout=120)
    assert r.returncode == 2 and "Traceback" not in r.stderr
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and "does not fit the model: field AEL lacks populations " \
        "['UK', 'UL']" in lines[0], r.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) in (["arch.yaml"], ["arch.yaml", "outputs"])
    assert not any(p.is_file() for p in (tmp_path / "outputs").rglob("*"))
