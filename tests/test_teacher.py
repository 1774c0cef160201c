"""The scripted teacher and demonstrator reach every outcome over the tested range, and the neck
keeps the red region centred wherever it is visible."""

import numpy as np
import pytest

from robots.outcome import ACTIONS, judge
from robots.retina import red_centroid
from robots.teacher import Teacher

CENTRE = np.array([8.0, 6.0])  # (col, row) of the retina's centre, in cells


@pytest.fixture(scope="module")
def teacher():
    return Teacher()


def worst_centroid_error(Vv: np.ndarray) -> float:
    classes = np.searchsorted([0.1, 0.5, 0.7], Vv.reshape(-1, 12, 16))
    errs = [np.abs(red_centroid(c) - CENTRE).max() for c in classes if (c == 3).any()]
    return max(errs)


@pytest.mark.parametrize("offset", [-3.0, -1.0, 1.0, 3.0])
@pytest.mark.parametrize("action", ACTIONS)
def test_teacher_sweep_offsets(teacher, action, offset):
    a = teacher.run(action, mode="self", offset_cm=offset).arrays()
    assert judge(a["block"]).label == action
    assert len(a["P"]) <= 200
    assert worst_centroid_error(a["Vv"]) <= 2.0


@pytest.mark.parametrize("view", [-25.0, -10.0, 10.0, 25.0])
@pytest.mark.parametrize("action", ACTIONS)
def test_demonstrator_sweep_views(teacher, action, view):
    a = teacher.run(action, mode="other", view_deg=view).arrays()
    assert judge(a["block"]).label == action
    assert worst_centroid_error(a["Vv"]) <= 2.0
    # the robot only watches: its arms stay at home
    assert np.abs(a["P"] - a["P"][0]).max() < 0.01


def test_actions_start_and_end_at_home(teacher):
    for action in ("RK", "UL"):
        a = teacher.run(action).arrays()
        np.testing.assert_allclose(a["P"][-1], a["P"][0], atol=0.02)
        assert a["labels"][0] == "H" and a["labels"][-1] == "H"
        # first half one primitive, second half the other, in order
        moving = [x for x in a["labels"] if x != "H"]
        assert moving[0] == action[0] and moving[-1] == action[1]


def test_outcome_check_rejects_what_did_not_happen(teacher):
    still = teacher.run("RK").arrays()["block"][:5]  # the home phase only: nothing moved
    assert judge(still).label == "??"
    rk = teacher.run("RK").arrays()["block"]
    assert not judge(rk).ok("UL") and not judge(rk).ok("RL")
    with pytest.raises(ValueError, match=r"\(T>=2, 7\)"):
        judge(np.zeros((5, 3)))
    with pytest.raises(ValueError, match="unknown action"):
        teacher.run("XX")
