"""Trained primitives regenerate (issue 3).

The committed checkpoint tests/data/regression/ is the shipped default model, made by our own
train.py (regenerate with `python tests/make_regression_checkpoint.py`). Closed-loop imagery from
each learned IS, with no sensory input at all, must reproduce the robot's own teaching sequence
of that action (object at offset 0) in decoded arm posture P at every step, and the primitive
classifier must name the action. Tolerances are in scaled joint units ([0, 1] over each joint's
range; 0.01 is about 1.5 deg on the shoulder), set with margin above what the shipped model
achieves (printed on failure).
"""

from pathlib import Path

import numpy as np
import pytest
import torch

from apps.train import DataConfig, EvalConfig, TrainApp, run
from mtrnn.trainer import LoopConfig
from robots.demos import load_demos

ROOT = Path(__file__).resolve().parent.parent
CKPT = ROOT / "tests" / "data" / "regression" / "checkpoint"
MAX_STEP_ERR = 0.10    # worst joint, worst step (shipped model: 0.049)
MEAN_ERR = 0.012       # mean over joints and steps (shipped model: 0.008)


@pytest.fixture(scope="module")
def teaching():
    return {d.action: d for d in load_demos(ROOT / "data/demos", modes=("self",))
            if d.offset_cm == 0}


@pytest.mark.parametrize("action", ["RK", "UK", "UL"])
def test_imagery_regenerates_the_teaching_sequence(brain, teaching, action):
    d = teaching[action]
    img = brain.imagine(brain.is_of(action)[None], steps=d.steps)["P"][0]
    err = np.abs(img - d.P)
    assert err.max(1).max() <= MAX_STEP_ERR, f"worst step error {err.max():.3f}"
    assert err.mean() <= MEAN_ERR, f"mean error {err.mean():.4f}"
    assert brain.classifier(img) == action


@pytest.mark.slow
def test_trained_actions_are_enacted_in_the_simulator(brain):
    """Acting in MuJoCo from each learned IS (offsets -2..+2 cm, seeded sensor and actuator
    noise, noise seeds 0, 1, 2): the shipped execution (mostly predicted input,
    `mtrnn.execute.FEEDBACK`; arm targets by inverting Eq 1, `mtrnn.execute.DECODE`) reaches
    the action's outcome in at least 40 of 45 runs and more often than feeding back only the
    real sensors (the paper's literal mode). The regression model: 15, 15, 15 against 14, 12,
    14; the margin allows for another CPU's rounding changing a run or two."""
    from mtrnn.execute import success_table

    def ok(**kw):
        tables = [success_table(brain, brain.actions, trials=1, noise=0.005, seed=s, **kw)
                  for s in (0, 1, 2)]
        return sum(r["ok"] for t in tables for r in t.values()), tables

    mixed, tables = ok()
    real, _ = ok(feedback=(1.0, 1.0, 1.0))
    assert mixed >= 40, tables
    assert mixed > real, (mixed, real)


def test_the_execution_table_does_not_depend_on_the_number_of_workers(brain):
    """Each run is seeded and acts on one torch thread, so running the table here or over
    forked workers gives the same outcomes (and so the same numbers on any core count)."""
    from mtrnn.execute import success_table

    kw = dict(offsets=(-2, 0, 2), trials=1, noise=0.005)
    here = success_table(brain, ["RK", "UL"], workers=1, **kw)
    assert success_table(brain, ["RK", "UL"], workers=2, **kw) == here


def test_the_untaught_composition_is_enacted_from_its_region_of_the_is_map(brain):
    """RL was never taught, yet the first model's IS map has an RL region (Arie et al. 2011
    Fig 12): acting out the deepest cell of that region (`mtrnn.ismap.deepest_cell`, as
    `python -m mtrnn.execute --region RL` does) carries the block right, then left, in MuJoCo.
    The regression model: 6 of 6 at -1 and 0 cm (seeded noise), 11 of 15 over -2..+2 cm."""
    from mtrnn.data import action_steps
    from mtrnn.execute import success_table
    from mtrnn.ismap import deepest_cell, is_map
    from mtrnn.planner import logit

    m = is_map(brain)
    cell = deepest_cell(m, "RL")
    assert cell is not None, m["share"]
    z = torch.as_tensor(logit(cell), dtype=brain.dtype)
    steps = action_steps(load_demos(ROOT / "data/demos", modes=("other",)), "RL")
    t = success_table(brain, ["RL"], offsets=(-1, 0), trials=2, noise=0.005,
                      intentions={"RL": (z, steps)})["RL"]
    assert t["ok"] >= 3, t


def test_deepest_cell_is_the_regions_interior():
    from mtrnn.ismap import deepest_cell, grid

    labels = np.full((5, 5), "UL")
    labels[2:, 2:] = "RL"
    m = {"n": 5, "labels": labels.tolist()}
    assert np.allclose(deepest_cell(m, "RL"), grid(5)[[4, 4]])
    assert deepest_cell(m, "UK") is None


def test_the_novel_action_is_not_regenerated(brain, teaching):
    """RL was never trained: no learned IS imagines it, and the checkpoint refuses to name one."""
    with pytest.raises(KeyError, match="not learned"):
        brain.is_of("RL")
    labels = [brain.classifier(brain.imagine(brain.is_of(a)[None])["P"][0])
              for a in brain.actions]
    assert "RL" not in labels


@pytest.mark.slow
@pytest.mark.parametrize("backend", ["numba", "torch"])
def test_training_from_scratch_reaches_the_stated_mse(tmp_path, backend):
    """300 epochs of the shipped defaults already reach the paper's MSE 0.000733 (the shipped
    run's training MSE first reaches it at epoch 200), on either backend (`mtrnn.backends`;
    about 25 s with numba, 60 s with torch's autograd on a 2-core machine)."""
    cfg = TrainApp(data=DataConfig(root=str(ROOT / "data/demos")), backend=backend,
                   loop=LoopConfig(epochs=300, checkpoint_every=300),
                   eval=EvalConfig(is_map_n=3, execute=False, recognize=False))
    summary = run(cfg, tmp_path / "run", log=lambda *_: None)
    assert summary["mse"] <= 0.000733
    assert summary["epochs"] == 300
    assert (summary["backend"], summary["device"]) == (backend, "cpu")


@pytest.mark.slow
def test_default_training_reaches_the_papers_mse(tmp_path):
    """The shipped defaults (1500 epochs, ~2 min here) end far below the paper's 0.000733 in
    the paper's open-loop MSE (measured 0.000154)."""
    cfg = TrainApp(data=DataConfig(root=str(ROOT / "data/demos")),
                   eval=EvalConfig(is_map_n=3, execute=False, recognize=False))
    summary = run(cfg, tmp_path / "run", log=lambda *_: None)
    assert summary["mse"] <= 0.000733
    assert summary["epoch_at_target"] is not None


@pytest.mark.parametrize("action", ["RK", "UK", "UL", "RL"])
def test_taught_postures_played_as_arm_targets_reach_their_outcomes(teaching, action):
    """The acting rule itself (next posture plus the servo-lag lead as the arm target,
    `mtrnn.execute.follow`) enacts each taught sequence in MuJoCo, with seeded noise: what
    acting from the network's predictions could reach at best."""
    from mtrnn.execute import follow
    from robots.env import EnvConfig, Hoap3Env

    d = teaching[action]
    env = Hoap3Env(EnvConfig(obs_noise=0.005, act_noise=0.005, seed=3))
    assert follow(env, d.P, d.offset_cm, seed=3).outcome.label == action


def test_course_figure_draws_each_action_at_each_offset_asked(tmp_path, monkeypatch):
    """`python -m mtrnn.execute --figure` draws the block's course at the --offsets given (the
    edges, where the imitated RL misses: docs/results.md), -2 and 0 cm when none are."""
    import matplotlib.pyplot as plt

    from mtrnn.execute import main

    png = tmp_path / "courses.png"
    opened = []
    real_subplots = plt.subplots

    def spy(*a, **kw):
        fig, axes = real_subplots(*a, **kw)
        opened.append(axes)
        return fig, axes

    monkeypatch.setattr(plt, "subplots", spy)
    main(["--checkpoint", str(CKPT.parent), "--actions", "RK", "--offsets", "1", "2.5",
          "--figure", str(png)])
    main(["--checkpoint", str(CKPT.parent), "--actions", "UK", "--figure", str(png)])
    assert png.stat().st_size > 10_000
    titles = [[ax.get_title() for ax in axes[0]] for axes in opened]
    assert titles == [["RK at +1 cm", "RK at +2.5 cm"], ["UK at -2 cm", "UK at +0 cm"]]
