"""The shipped demonstrations, their loader's validation and the recorder's guarantees."""

import json
import shutil
from pathlib import Path

import numpy as np
import pytest

from robots.demos import DemoError, load_demos, load_folders, npz_bytes
from robots.model import SceneModel, mjcf_sha256
from robots.record import record, sequence_plan

DEMOS = Path(__file__).resolve().parent.parent / "data" / "demos"


def test_shipped_index():
    index = json.loads((DEMOS / "index.json").read_text())
    assert index["schema_version"] == 1
    assert index["mjcf_sha256"] == mjcf_sha256(), "MJCF changed: python -m robots.record"
    seqs = index["sequences"]
    assert len(seqs) == 24
    assert all(s["outcome_ok"] for s in seqs)
    assert {(s["mode"], s["action"]) for s in seqs} == {
        (m, a) for m in ("self", "other") for a in ("RK", "RL", "UK", "UL")}
    assert sorted({s["offset_cm"] for s in seqs if s["mode"] == "self"}) == [-2, 0, 2]
    assert sorted({s["view_deg"] for s in seqs if s["mode"] == "other"}) == [-15, 0, 15]
    demos = load_demos(DEMOS)
    assert all(d.steps == s["steps"] for d, s in zip(demos, seqs, strict=True))


@pytest.fixture(scope="module")
def recorded(tmp_path_factory):
    out = tmp_path_factory.mktemp("rec") / "demos"
    record(out, verbose=False)
    return out


#: How far a new recording may be from the shipped files. MuJoCo's floats differ in the last
#: bits across CPUs (seen: ~8e-10 in P, ~8e-7 in the block pose), and contacts can grow such a
#: difference, so floats are compared within these absolute tolerances (scaled units for P, Vd,
#: target; metres and quaternion components for block, qpos), and a retina cell may flip where a
#: ray grazes an edge: at most `VV_CELLS` of all cells. On one machine recordings are identical.
TOL = {"P": 1e-5, "Vd": 1e-5, "target": 1e-5, "block": 1e-4, "qpos": 1e-4}
VV_CELLS = 0.001
#: From a sequence's first flipped retina cell on, the neck (which tracks what the retina sees:
#: Vd and the neck's qpos) may follow the flip by this much (scaled units and radians); the arms
#: and the block stay within `TOL`. Seen on an AMD EPYC VM: a flip at step 97 of
#: self_RK_offset-2cm moved Vd by up to 0.025 and the neck joints by 0.046 rad for 24 steps,
#: with P within 1e-9 and the block within 7e-9.
NECK_AFTER_FLIP = 0.1


def test_recording_is_deterministic_and_matches_shipped(recorded, tmp_path):
    again = tmp_path / "again"
    record(again, verbose=False)
    for d1, d2 in zip(load_demos(recorded), load_demos(again), strict=True):   # same machine
        for k in d1.arrays:
            np.testing.assert_array_equal(d1.arrays[k], d2.arrays[k], err_msg=d1.file)
    assert (recorded / "index.json").read_text() == (again / "index.json").read_text()
    flipped = cells = 0
    neck = {"Vd": slice(None), "qpos": SceneModel.load().neck_qpos}   # the neck's columns
    for d1, d2 in zip(load_demos(recorded), load_demos(DEMOS), strict=True):   # any machine
        assert d1.file == d2.file and d1.steps == d2.steps
        np.testing.assert_array_equal(d1.labels, d2.labels, err_msg=d1.file)
        steps = np.nonzero((d1.Vv != d2.Vv).any(axis=1))[0]
        f = steps[0] if len(steps) else d1.steps
        for k, tol in TOL.items():
            a1, a2 = d1.arrays[k], d2.arrays[k]
            if k in neck:
                cols = neck[k]
                _close(a1[:f, cols], a2[:f, cols], tol, f"{d1.file} {k} neck")
                _close(a1[f:, cols], a2[f:, cols], NECK_AFTER_FLIP,
                       f"{d1.file} {k} neck after a flip")
                rest = np.ones(a1.shape[1], dtype=bool)
                rest[cols] = False
                a1, a2 = a1[:, rest], a2[:, rest]
            _close(a1, a2, tol, f"{d1.file} {k}")
        flipped += int((d1.Vv != d2.Vv).sum())
        cells += d1.Vv.size
    assert flipped <= VV_CELLS * cells, f"{flipped} of {cells} retina cells differ"
    new, shipped = (json.loads((p / "index.json").read_text()) for p in (recorded, DEMOS))
    for e1, e2 in zip(new["sequences"], shipped["sequences"], strict=True):
        assert {k: v for k, v in e1.items() if k != "sha256"} == \
            {k: v for k, v in e2.items() if k != "sha256"}
    assert {k: v for k, v in new.items() if k != "sequences"} == \
        {k: v for k, v in shipped.items() if k != "sequences"}


def _close(a, b, atol: float, what: str) -> None:
    np.testing.assert_allclose(a, b, rtol=0, atol=atol, err_msg=what)


def test_interrupted_recording_leaves_previous_data(recorded, tmp_path):
    out = tmp_path / "demos"
    shutil.copytree(recorded, out)
    before = {p.name: p.read_bytes() for p in out.iterdir()}

    def stop(i, entry):
        if i == 3:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        record(out, on_sequence=stop, verbose=False)
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["demos"]  # no temporary leftovers


def _damage(root: Path, name: str, edit) -> None:
    path = root / name
    with np.load(path, allow_pickle=False) as z:
        arrays = {k: z[k] for k in z.files}
    edit(arrays)
    path.write_bytes(npz_bytes(arrays))
    index = json.loads((root / "index.json").read_text())
    for e in index["sequences"]:
        if e["file"] == name:
            e.pop("sha256")  # a hand-edited file without a hash: the checks must still catch it
    (root / "index.json").write_text(json.dumps(index))


FILE = "self_RK_offset+0cm.npz"


@pytest.mark.parametrize("edit,message", [
    (lambda a: a.pop("Vv"), "missing array 'Vv'"),
    (lambda a: a.update(P=a["P"][:, :7]), "'P' has shape"),
    (lambda a: a["Vd"].__setitem__((3, 1), np.nan), "'Vd' has NaN"),
    (lambda a: a.update(P=a["P"] * 2), "'P' outside [0, 1]"),
    (lambda a: a.update(Vv=a["Vv"] + 0.01), "'Vv' holds values"),
    (lambda a: a["labels"].__setitem__(4, "Z"), "unknown primitive labels"),
    (lambda a: a.update(block=a["block"][:-1]), "'block' has 120 steps"),
])
def test_malformed_file_gets_one_clear_error(recorded, tmp_path, edit, message):
    root = tmp_path / "demos"
    shutil.copytree(recorded, root)
    _damage(root, FILE, edit)
    with pytest.raises(DemoError) as err:
        load_demos(root)
    assert len(err.value.problems) == 1
    assert FILE in str(err.value) and message in str(err.value)


def _index_edit(root: Path, edit) -> None:
    index = json.loads((root / "index.json").read_text())
    edit(index)
    (root / "index.json").write_text(json.dumps(index))


@pytest.mark.parametrize("edit,message", [
    (lambda i: i.update(schema_version=99), "schema_version is 99"),
    (lambda i: i["sequences"][1].update(action="RX"), "'action' must be one of RK, RL, UK, UL, "
                                                      "got 'RX'"),
    (lambda i: i["sequences"][1].update(mode="both"), "'mode' must be one of self, other, got "
                                                      "'both'"),
    (lambda i: i["sequences"][1].pop("steps"), "missing key 'steps'"),
])
def test_malformed_index_gets_one_clear_error(recorded, tmp_path, edit, message):
    root = tmp_path / "demos"
    shutil.copytree(recorded, root)
    _index_edit(root, edit)
    with pytest.raises(DemoError, match=message) as err:
        load_demos(root)
    assert len(err.value.problems) == 1


def test_corrupt_or_truncated_file(recorded, tmp_path):
    root = tmp_path / "demos"
    shutil.copytree(recorded, root)
    data = (root / FILE).read_bytes()
    (root / FILE).write_bytes(data[: len(data) // 2])
    with pytest.raises(DemoError, match="do not match the sha256"):
        load_demos(root)
    _index_edit(root, lambda i: [e.pop("sha256") for e in i["sequences"]])
    with pytest.raises(DemoError, match="cannot be read as .npz"):
        load_demos(root)
    (root / "index.json").write_text("{not json")
    with pytest.raises(DemoError, match="not valid JSON"):
        load_demos(root)


def test_several_problems_are_reported_together(recorded, tmp_path):
    root = tmp_path / "demos"
    shutil.copytree(recorded, root)
    _damage(root, FILE, lambda a: a.pop("Vv"))
    _index_edit(root, lambda i: i["sequences"][5].update(action="??"))
    with pytest.raises(DemoError) as err:
        load_demos(root)
    assert len(err.value.problems) == 2


def test_plan_is_the_papers():
    plan = sequence_plan()
    assert len(plan) == 24 and len(set(plan)) == 24


SETDOWN = DEMOS.parent / "demos_setdown"


def test_the_setdown_corpus_moves_the_block_before_l(tmp_path):
    """data/demos_setdown (the imitation's extra teaching): the robot's own UL at the shipped
    offsets, with U setting the block down about 2 cm to the right, so that L grasps it
    elsewhere than where it started; a new recording matches the shipped files (same
    tolerances as above)."""
    record(tmp_path / "sd", verbose=False, corpus="setdown")
    new, shipped = load_demos(tmp_path / "sd"), load_demos(SETDOWN)
    assert [(d.action, d.mode, d.offset_cm, d.set_down_cm) for d in shipped] == [
        ("UL", "self", o, 2.0) for o in (-2.0, 0.0, 2.0)]
    for d1, d2 in zip(new, shipped, strict=True):
        assert d1.file == d2.file and d1.outcome_ok
        for k, tol in TOL.items():
            np.testing.assert_allclose(d1.arrays[k], d2.arrays[k], rtol=0, atol=tol,
                                       err_msg=f"{d1.file} {k}")
    plain = {d.offset_cm: d for d in load_demos(DEMOS, actions=("UL",), modes=("self",))}
    for d in shipped:
        p = plain[d.offset_cm]
        at_l = int(np.argmax(d.labels == "L"))
        assert at_l == int(np.argmax(p.labels == "L")) > 0
        moved = [x.block[at_l, 1] - x.block[0, 1] for x in (d, p)]     # where L begins; + left
        assert abs(moved[1]) < 0.01 and moved[0] < -0.01, (d.file, moved)
        assert moved[1] - moved[0] > 0.015, (d.file, moved)


def test_sequences_differing_only_by_the_set_down_are_two(tmp_path):
    root = tmp_path / "d"
    shutil.copytree(SETDOWN, root)
    index = json.loads((root / "index.json").read_text())
    twin = dict(index["sequences"][0], file="twin.npz", set_down_cm=1.0)
    shutil.copy(root / index["sequences"][0]["file"], root / "twin.npz")
    index["sequences"].append(twin)
    (root / "index.json").write_text(json.dumps(index))
    assert [d.set_down_cm for d in load_demos(root)] == [2.0, 2.0, 2.0, 1.0]
    index["sequences"][-1]["set_down_cm"] = 2.0
    (root / "index.json").write_text(json.dumps(index))
    with pytest.raises(DemoError, match="repeats the 'action', 'mode', 'offset_cm', 'view_deg' "
                                        "and 'set_down_cm' of sequences\\[0\\]"):
        load_demos(root)
    index["sequences"][-1]["set_down_cm"] = "far"
    (root / "index.json").write_text(json.dumps(index))
    with pytest.raises(DemoError, match="'set_down_cm' must be a number in \\[-5, 5\\], got"):
        load_demos(root)


def test_a_sequence_in_two_folders_is_refused(tmp_path):
    """Folders loaded together (data.root and data.extra) may not hold the same sequence twice:
    it would weigh double in training without a word. Each repeat is named with the folder
    that had it first; folders that only add new sequences load as one list."""
    assert len(load_folders([DEMOS, SETDOWN])) == 27
    copy = tmp_path / "demos_copy"
    shutil.copytree(SETDOWN, copy)
    with pytest.raises(DemoError, match="3 problems") as ex:
        load_folders([DEMOS, SETDOWN, copy])
    first = load_demos(SETDOWN)[0]
    assert ex.value.problems[0] == (
        f"{copy / first.file}: repeats {SETDOWN / first.file} of an earlier folder (UL self "
        "offset -2 cm view 0 deg set-down 2 cm); leave one of the two folders out")
    # the selection counts: a folder whose repeats are not selected adds nothing, and is fine
    assert len(load_folders([DEMOS, copy], actions=("RK", "UK"))) == 12
