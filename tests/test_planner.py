"""Planning by initial-state search: the search finding the
learned ways to a goal with the committed regression model (RK, UK, UL)."""

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import torch

from mtrnn.planner import PlannerConfig, goal_of, search
from robots.goal import GoalConfig, goal_observation

ROOT = Path(__file__).resolve().parent.parent


@pytest.mark.parametrize("softmin", [0.0, 0.02])
def test_goal_loss_gradient_matches_autograd(brain, softmin):
    from mtrnn.planner import MODALITIES, min_distance_loss
    g = torch.Generator().manual_seed(3)
    goal = {k: torch.rand(brain.maps[k].ref.shape[1], generator=g, dtype=torch.float64)
            for k in MODALITIES}
    T, B = 30, 4
    y = torch.softmax(torch.randn(T, B, sum(brain.sizes), generator=g, dtype=torch.float64),
                      -1).requires_grad_(True)
    best, grad = min_distance_loss(brain, goal, {"P": 1.0, "Vd": 0.5, "Vv": 2.0}, 5,
                                   softmin)(y.detach())
    refs, a = [], 0
    for k, n in zip(MODALITIES, brain.sizes, strict=True):
        refs.append((k, a, n))
        a += n
    w = {"P": 1.0, "Vd": 0.5, "Vv": 2.0}
    d = sum(w[k] * ((y[..., a:a + n] @ brain.maps[k].ref.to(y) - goal[k]) ** 2).mean(-1)
            for k, a, n in refs)[5:]
    L = (torch.softmax(-d / softmin, 0) * d).sum(0) if softmin else d.min(0).values
    L.sum().backward()
    torch.testing.assert_close(best, d.min(0).values.detach())
    torch.testing.assert_close(grad, y.grad, rtol=1e-6, atol=1e-9)


@pytest.mark.slow
def test_iis_map_mostly_converges_to_the_ways_to_left(brain):
    # Issue 4 asks >= 80 % of the 11 x 11 starts to reach the goal by RL or UL (Fig 17) on the
    # model after imitation (the shipped main job: 93 %; README). This is the regression
    # model, the first training (UL taught, RL only as an untaught region): 73 of 121 (60 %;
    # UL 41, RL 32) here; the floor (65) guards the search against regressing, with room for
    # another CPU's rounding.
    from mtrnn.planner import grid_starts
    g = GoalConfig(**__import__("yaml").safe_load((ROOT / "conf/goal/left.yaml").read_text()))
    res = search(brain, goal_of(goal_observation(g), brain), PlannerConfig(),
                 start_activations=grid_starts(11))
    ok = sum(r and lab in ("RL", "UL") for lab, r in zip(res["labels"], res["reached"],
                                                          strict=True))
    assert ok >= 65, ok


@pytest.mark.slow
def test_knocked_over_goal_is_reached_by_the_knocking_actions(brain):
    g = GoalConfig(name="knocked_right", block_x=0.12, block_y=-0.05, yaw_deg=0, lying=True,
                   success={"second": "K"})
    goal = goal_of(goal_observation(g), brain)
    res = search(brain, goal, PlannerConfig(starts=16, iterations=60))
    labels = {p["label"] for p in res["plans"]}
    assert labels and labels <= {"RK", "UK"}
    assert all(p["distance"] <= 0.003 for p in res["plans"])


@pytest.mark.slow
def test_unreachable_goal_is_not_reported_reached(brain):
    goal = goal_of(goal_observation(GoalConfig(name="held_up", block_x=0.12, block_y=0.017,
                                               yaw_deg=0, block_lift=0.1, hold=True)), brain)
    res = search(brain, goal, PlannerConfig(starts=16, iterations=60))
    assert res["plans"] == []
    assert not any(res["reached"]) and min(res["distance"]) > 0.003


@pytest.mark.parametrize("softmin", [PlannerConfig().softmin, 0.0])
def test_left_goal_is_reached_by_ul_and_executed(brain, softmin):
    """The regression model was taught RK, UK, UL: for `left` the search (plan.py's 32 starts,
    with the shipped soft minimum and with the paper's hard one) finds UL (and RL from the RL
    region its IS map grew without being taught, never RK or UK), and enacting the UL plan in
    MuJoCo leaves the block in the left region (y 0.058 and 0.059 m; with the all-real input
    0.041, short of the region, and 0.059)."""
    from mtrnn.execute import execute
    from robots.env import Hoap3Env
    from robots.goal import reached

    g = GoalConfig()
    res = search(brain, goal_of(goal_observation(g), brain), PlannerConfig(starts=32,
                                                                            softmin=softmin))
    labels = [p["label"] for p in res["plans"]]
    assert "UL" in labels and set(labels) <= {"UL", "RL"}
    plan = res["plans"][labels.index("UL")]
    ex = execute(brain, torch.tensor(plan["is"]), Hoap3Env(), 0.0, steps=plan["t_star"] + 15)
    assert reached(g, ex.outcome, ex.block), ex.outcome


@pytest.mark.slow
def test_the_search_finds_the_same_plans_on_both_backends(brain):
    """plan.py's search with the IS gradients of the torch backend (autograd, any device)
    and of the numba one (hand-written, CPU): the same label and, to float32 precision, the
    same distance for every start."""
    goal = goal_of(goal_observation(GoalConfig()), brain)
    a, b = (search(brain, goal, PlannerConfig(starts=16), backend=k) for k in ("numba", "torch"))
    assert a["labels"] == b["labels"] and a["reached"] == b["reached"]
    assert [p["label"] for p in a["plans"]] == [p["label"] for p in b["plans"]]
    np.testing.assert_allclose(a["distance"], b["distance"], rtol=1e-3, atol=1e-6)


@pytest.mark.parametrize("args,needle", [
    (["goal=nowhere"], "unknown goal 'nowhere'; goals: held_up, knocked_right, left"),
    (["model.n_fast=64"], "another model size (n_fast: checkpoint 100 vs config 64)"),
    (["feedback=[2,0,0]"], "feedback must be three shares in [0, 1]"),
    (["decode=median"], "decode must be one of inverse, mean, got 'median'"),
    (["planner.startz=3"], "Key 'startz' not in 'PlannerConfig'"),
])
def test_plan_py_bad_input_is_one_line(tmp_path, args, needle):
    """plan.py refuses an unknown goal (listing the goals there are), a checkpoint of another
    model size and a bad execution setting, each with one line and exit status 2."""
    r = subprocess.run([sys.executable, str(ROOT / "plan.py"), *args,
                        f"checkpoint={ROOT / 'tests/data/regression'}",
                        f"hydra.run.dir={tmp_path / 'run'}"], capture_output=True, text=True,
                       cwd=ROOT, timeout=120)
    assert r.returncode == 2, r.stderr
    assert len(r.stderr.strip().splitlines()) == 1, r.stderr
    assert needle in r.stderr
    assert not (tmp_path / "run" / "summary.json").exists()
